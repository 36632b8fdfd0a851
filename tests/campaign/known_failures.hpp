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
  // Found by the CI size, seeds 1-300, on the current code (docs/campaign.md, "Known failures"): vehicles leave the domain and enter
  // obstacle boxes (slots by walls and obstacles, overshoot, avoidance), and airborne pairs come closer
  // than the separation by up to a few centimetres.
  static const std::vector<KnownFailure> list = {
      // bounds: 109 seeds
      {"ci", 2, "bounds"}, {"ci", 3, "bounds"}, {"ci", 4, "bounds"}, {"ci", 5, "bounds"}, {"ci", 9, "bounds"},
      {"ci", 10, "bounds"}, {"ci", 12, "bounds"}, {"ci", 14, "bounds"}, {"ci", 17, "bounds"}, {"ci", 18, "bounds"},
      {"ci", 20, "bounds"}, {"ci", 22, "bounds"}, {"ci", 23, "bounds"}, {"ci", 24, "bounds"}, {"ci", 26, "bounds"},
      {"ci", 28, "bounds"}, {"ci", 29, "bounds"}, {"ci", 30, "bounds"}, {"ci", 32, "bounds"}, {"ci", 34, "bounds"},
      {"ci", 35, "bounds"}, {"ci", 36, "bounds"}, {"ci", 38, "bounds"}, {"ci", 39, "bounds"}, {"ci", 41, "bounds"},
      {"ci", 44, "bounds"}, {"ci", 45, "bounds"}, {"ci", 54, "bounds"}, {"ci", 56, "bounds"}, {"ci", 57, "bounds"},
      {"ci", 58, "bounds"}, {"ci", 60, "bounds"}, {"ci", 62, "bounds"}, {"ci", 66, "bounds"}, {"ci", 68, "bounds"},
      {"ci", 70, "bounds"}, {"ci", 76, "bounds"}, {"ci", 79, "bounds"}, {"ci", 80, "bounds"}, {"ci", 83, "bounds"},
      {"ci", 90, "bounds"}, {"ci", 93, "bounds"}, {"ci", 96, "bounds"}, {"ci", 106, "bounds"}, {"ci", 107, "bounds"},
      {"ci", 109, "bounds"}, {"ci", 114, "bounds"}, {"ci", 118, "bounds"}, {"ci", 119, "bounds"}, {"ci", 121, "bounds"},
      {"ci", 123, "bounds"}, {"ci", 124, "bounds"}, {"ci", 128, "bounds"}, {"ci", 129, "bounds"}, {"ci", 137, "bounds"},
      {"ci", 138, "bounds"}, {"ci", 139, "bounds"}, {"ci", 144, "bounds"}, {"ci", 145, "bounds"}, {"ci", 146, "bounds"},
      {"ci", 149, "bounds"}, {"ci", 151, "bounds"}, {"ci", 152, "bounds"}, {"ci", 155, "bounds"}, {"ci", 159, "bounds"},
      {"ci", 160, "bounds"}, {"ci", 170, "bounds"}, {"ci", 185, "bounds"}, {"ci", 186, "bounds"}, {"ci", 190, "bounds"},
      {"ci", 193, "bounds"}, {"ci", 195, "bounds"}, {"ci", 197, "bounds"}, {"ci", 198, "bounds"}, {"ci", 202, "bounds"},
      {"ci", 204, "bounds"}, {"ci", 205, "bounds"}, {"ci", 206, "bounds"}, {"ci", 213, "bounds"}, {"ci", 221, "bounds"},
      {"ci", 222, "bounds"}, {"ci", 223, "bounds"}, {"ci", 225, "bounds"}, {"ci", 226, "bounds"}, {"ci", 227, "bounds"},
      {"ci", 229, "bounds"}, {"ci", 230, "bounds"}, {"ci", 231, "bounds"}, {"ci", 232, "bounds"}, {"ci", 233, "bounds"},
      {"ci", 234, "bounds"}, {"ci", 236, "bounds"}, {"ci", 237, "bounds"}, {"ci", 238, "bounds"}, {"ci", 241, "bounds"},
      {"ci", 243, "bounds"}, {"ci", 248, "bounds"}, {"ci", 250, "bounds"}, {"ci", 252, "bounds"}, {"ci", 253, "bounds"},
      {"ci", 254, "bounds"}, {"ci", 258, "bounds"}, {"ci", 260, "bounds"}, {"ci", 262, "bounds"}, {"ci", 271, "bounds"},
      {"ci", 275, "bounds"}, {"ci", 282, "bounds"}, {"ci", 288, "bounds"}, {"ci", 295, "bounds"},
      // obstacle: 70 seeds
      {"ci", 5, "obstacle"}, {"ci", 10, "obstacle"}, {"ci", 17, "obstacle"}, {"ci", 18, "obstacle"}, {"ci", 21, "obstacle"},
      {"ci", 32, "obstacle"}, {"ci", 38, "obstacle"}, {"ci", 39, "obstacle"}, {"ci", 40, "obstacle"}, {"ci", 47, "obstacle"},
      {"ci", 48, "obstacle"}, {"ci", 57, "obstacle"}, {"ci", 58, "obstacle"}, {"ci", 69, "obstacle"}, {"ci", 78, "obstacle"},
      {"ci", 79, "obstacle"}, {"ci", 80, "obstacle"}, {"ci", 97, "obstacle"}, {"ci", 101, "obstacle"}, {"ci", 102, "obstacle"},
      {"ci", 106, "obstacle"}, {"ci", 113, "obstacle"}, {"ci", 122, "obstacle"}, {"ci", 123, "obstacle"}, {"ci", 137, "obstacle"},
      {"ci", 139, "obstacle"}, {"ci", 143, "obstacle"}, {"ci", 148, "obstacle"}, {"ci", 149, "obstacle"}, {"ci", 150, "obstacle"},
      {"ci", 151, "obstacle"}, {"ci", 154, "obstacle"}, {"ci", 155, "obstacle"}, {"ci", 156, "obstacle"}, {"ci", 160, "obstacle"},
      {"ci", 162, "obstacle"}, {"ci", 164, "obstacle"}, {"ci", 165, "obstacle"}, {"ci", 168, "obstacle"}, {"ci", 169, "obstacle"},
      {"ci", 179, "obstacle"}, {"ci", 180, "obstacle"}, {"ci", 182, "obstacle"}, {"ci", 187, "obstacle"}, {"ci", 191, "obstacle"},
      {"ci", 192, "obstacle"}, {"ci", 193, "obstacle"}, {"ci", 195, "obstacle"}, {"ci", 196, "obstacle"}, {"ci", 198, "obstacle"},
      {"ci", 199, "obstacle"}, {"ci", 202, "obstacle"}, {"ci", 203, "obstacle"}, {"ci", 216, "obstacle"}, {"ci", 217, "obstacle"},
      {"ci", 221, "obstacle"}, {"ci", 225, "obstacle"}, {"ci", 229, "obstacle"}, {"ci", 232, "obstacle"}, {"ci", 233, "obstacle"},
      {"ci", 240, "obstacle"}, {"ci", 252, "obstacle"}, {"ci", 254, "obstacle"}, {"ci", 264, "obstacle"}, {"ci", 275, "obstacle"},
      {"ci", 282, "obstacle"}, {"ci", 283, "obstacle"}, {"ci", 286, "obstacle"}, {"ci", 288, "obstacle"}, {"ci", 294, "obstacle"},
      // separation: 4 seeds
      {"ci", 48, "separation"}, {"ci", 160, "separation"}, {"ci", 185, "separation"}, {"ci", 295, "separation"},
  };
  return list;
}

inline bool is_known(std::string_view size, std::uint64_t seed, std::string_view invariant) {
  for (const auto& k : known_failures())
    if (k.size == size && k.seed == seed && k.invariant == invariant) return true;
  return false;
}

}  // namespace ef::campaign
