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
  // Found by the CI size, seeds 1-300, on the current code (docs/campaign.md, "Known failures"). Walls are
  // hard limits since FreeSpace (no bounds or obstacle entry is left of the 109 and 70 seeds before); what
  // remains is airborne pairs coming closer than the separation by up to 3 cm in crowds.
  static const std::vector<KnownFailure> list = {
      {"ci", 56, "separation"},
      {"ci", 185, "separation"},
      {"ci", 295, "separation"},
      // Kept files of the long size (tests/campaign/failures/long-*.yaml), replayed by the regression test.
      {"long", 3, "separation"},
      {"long", 14, "given-up"},
      {"long", 52, "separation"},
      {"long", 7, "separation"},
      {"long", 7, "given-up"},
  };
  return list;
}

inline bool is_known(std::string_view size, std::uint64_t seed, std::string_view invariant) {
  for (const auto& k : known_failures())
    if (k.size == size && k.seed == seed && k.invariant == invariant) return true;
  return false;
}

}  // namespace ef::campaign
