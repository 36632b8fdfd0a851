// The one list of known failures of the swap and crossing tests: (test, id, kind) triples found by
// them and reported, each kind with a representative scenario in tests/track/crossings/ that
// `eventfleet track FILE` replays. A listed triple is printed as "known" and does not fail its test; every
// other failure does. Remove an entry when its cause is fixed (the test then says it no longer fails).
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

namespace ef::track_tests {

struct KnownFailure {
  std::string_view test;  // "swap" (id = N, sweep radius) or "crossing" (id = seed)
  std::uint64_t id;
  std::string_view kind;  // "separation" (a pair closer than the separation at some 1 ms step) or
                          // "arrival" (a UAV not at its goal within 3x its straight-line time)
};

inline const std::vector<KnownFailure>& known_failures() {
  // The sweep N = 2..32 and the long crossing size, seeds 1-1000, keep the separation in every run, and
  // every UAV of the 10 958 of the long size arrives within its 3x bound (docs/avoidance.md, "Swaps for
  // every N and random crossings"; the last late one, seed 596, 3.07x before the follower sped up at
  // 2 m/s^2). The representative scenarios of the failures fixed stay in tests/track/crossings/ as
  // regressions.
  static const std::vector<KnownFailure> list = {};
  return list;
}

inline bool is_known(std::string_view test, std::uint64_t id, std::string_view kind) {
  for (const auto& k : known_failures())
    if (k.test == test && k.id == id && k.kind == kind) return true;
  return false;
}

}  // namespace ef::track_tests
