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
  // Found by the CI size, seeds 1-300, and the long size, seeds 1-100, on the current code (docs/campaign.md,
  // "Known failures"), and the nightly size (CI seeds 1-10 000). No seed of these sizes breaks the
  // separation, the bounds or the obstacles since the barrier counts the set-point's feed-forward
  // acceleration, judges the neighbour's credit a lag ahead and counts again the neighbours a push meets
  // (docs/avoidance.md). What remains is events by walls and obstacles whose UAVs stay stalled,
  // which the resolution gives up (liveness holds: the mission ends and the event is rejected with its
  // reason), kept in tests/campaign/failures/ (ci-4127, ci-9159, long-56, long-76; the others there no longer
  // give an event up). long-56 (an m = 4 event beside a box corner) and ci-9159 (an m = 3 event by the wall
  // beside a box) appeared when the coverage optimiser began moving meeting UAVs as one (other coverage
  // positions, so other flights to the same events). long-59 (an m = 4 event by the domain's side, rejected
  // after its UAVs stayed stalled) appeared when UAVs on events on their own began holding outside their
  // slots (docs/mission.md, "Holding outside the ring"); a neutral perturbation of the flights (the
  // follower's ramp-up at 1.0001 instead of 1 m/s^2) moved one other long seed (5) to a given-up event
  // the same way, so these few entries follow the exact flights rather than a rule.
  static const std::vector<KnownFailure> list = {
      {"ci", 4127, "given-up"},
      {"ci", 9159, "given-up"},
      {"long", 56, "given-up"},
      {"long", 59, "given-up"},
      {"long", 76, "given-up"},
  };
  return list;
}

inline bool is_known(std::string_view size, std::uint64_t seed, std::string_view invariant) {
  for (const auto& k : known_failures())
    if (k.size == size && k.seed == seed && k.invariant == invariant) return true;
  return false;
}

}  // namespace ef::campaign
