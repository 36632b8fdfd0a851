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
  // Found on main at 4ca7b97 (docs/avoidance.md, "Swaps for every N and random crossings"): the sweep N = 2..32 and
  // the long crossing size, seeds 1-1000 (the CI size, seeds 1-190, meets 147 and 22).
  static const std::vector<KnownFailure> list = {
      // separation: a pair side by side at about one separation while the vertical way out spreads them
      // in altitude; 1.4-2.2 cm short of it, for up to 1.16 s in all (crossings/swap-17-separation.yaml,
      // crossings/crossing-147-separation.yaml)
      {"swap", 17, "separation"},
      {"swap", 24, "separation"},
      {"crossing", 147, "separation"},
      {"crossing", 715, "separation"},
      // arrival: one UAV 0.8-12 % past its 3x bound (3.03x-3.35x its straight-line time), held near its goal
      // or on its path by neighbours within about two separations, moving or parked at their own goals
      // (crossings/crossing-574-arrival.yaml)
      {"crossing", 22, "arrival"},
      {"crossing", 298, "arrival"},
      {"crossing", 418, "arrival"},
      {"crossing", 573, "arrival"},
      {"crossing", 574, "arrival"},
      {"crossing", 967, "arrival"},
      {"crossing", 993, "arrival"},
  };
  return list;
}

inline bool is_known(std::string_view test, std::uint64_t id, std::string_view kind) {
  for (const auto& k : known_failures())
    if (k.test == test && k.id == id && k.kind == kind) return true;
  return false;
}

}  // namespace ef::track_tests
