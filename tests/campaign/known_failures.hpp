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
  // Found by the CI size, seeds 1-300, the long size, seeds 1-100, and the nightly size (CI seeds 1-10 000), on
  // the current code (docs/campaign.md, "Known failures"): none. No seed of these sizes breaks the separation,
  // the bounds or the obstacles since the barrier's fixes (docs/avoidance.md), and none gives an event up since
  // an event's UAVs go in one at a time where they wall each other in (docs/liveness.md, "Entry in order"):
  // the five that did (ci-4127, ci-9159, long-56, long-59, long-76, events by walls and box corners whose
  // last UAV could not get past those already there) are served now and stay in tests/campaign/failures/.
  static const std::vector<KnownFailure> list = {};
  return list;
}

inline bool is_known(std::string_view size, std::uint64_t seed, std::string_view invariant) {
  for (const auto& k : known_failures())
    if (k.size == size && k.seed == seed && k.invariant == invariant) return true;
  return false;
}

}  // namespace ef::campaign
