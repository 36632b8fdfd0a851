// The one list of known campaign failures: (size, seed, invariant) triples found by the campaign and
// reported, whose scenario files are kept in tests/campaign/failures/. A listed triple is printed as
// "known" and does not fail the test; every other violation does. Remove an entry when its bug is fixed.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

namespace ef::campaign {

struct KnownFailure {
  std::string_view size;       // "ci" or "long": the generator size the seed was drawn with
  std::uint64_t seed;
  std::string_view invariant;  // Violation::invariant
};

inline const std::vector<KnownFailure>& known_failures() {
  static const std::vector<KnownFailure> list = {
  };
  return list;
}

inline bool is_known(std::string_view size, std::uint64_t seed, std::string_view invariant) {
  for (const auto& k : known_failures())
    if (k.size == size && k.seed == seed && k.invariant == invariant) return true;
  return false;
}

}  // namespace ef::campaign
