// A `track` scenario (its paths and vehicle block) written as scenario YAML that `eventfleet track FILE`
// replays: every number in the shortest form that reads back to the same double, so the file flies
// exactly the run the test flew.
#pragma once

#include <string>
#include <string_view>

#include "core/scenario.hpp"

namespace ef::track_tests {

// The scenario's open waypoint paths (3-D points), one fleet vehicle per path starting at its first point,
// in a 2-D domain that holds every point with a 1 m margin. `comment`: lines written first, each as
// "# line". Closed (Lissajous) paths are not written: throws std::invalid_argument.
std::string track_yaml(const Scenario& scenario, std::string_view comment);

}  // namespace ef::track_tests
