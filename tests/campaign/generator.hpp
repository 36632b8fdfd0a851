// Random missions from a seed, as scenario YAML text (version 1, normative keys only): the inputs of the
// randomized campaign (campaign_test.cpp). One seed always gives the same text.
#pragma once

#include <cstdint>
#include <string>

namespace ef::campaign {

// How big the missions get. The CI size keeps fleets and durations small; the long size spans the whole
// range of the brief (2-30 vehicles, 30-120 s).
struct GeneratorSize {
  int min_vehicles = 2;
  int max_vehicles = 30;
  double min_duration = 30.0;  // simulated seconds
  double max_duration = 120.0;
};

GeneratorSize ci_size();
GeneratorSize long_size();

// The scenario text of mission `seed` (its `seed:` key is `seed` too).
std::string generate_mission(std::uint64_t seed, const GeneratorSize& size);

}  // namespace ef::campaign
