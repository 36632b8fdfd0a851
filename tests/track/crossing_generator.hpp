// Random crossings in the open: N UAVs fly straight from random starts to random goals, all at one
// altitude, in a square with nothing else in it. One seed always gives the same fleet.
//
//   N        2 + (seed - 1) mod 19: seeds 1..19 give N = 2..20, and every run of 19 seeds covers each N once
//   square   side max(4 m, 2 sqrt(N) m): 4 m^2 per UAV (N >= 4), [0, side]^2 at z = 1 m
//   starts   uniform, each at least separation + 0.1 m (0.6 m) from every other start
//   goals    uniform, each at least 0.6 m from every other goal, and at least half the side from its own
//            start (so that paths cross the square and the 3x bound is not eaten up by the acceleration
//            and braking of a short hop)
// Coordinates are rounded to the millimetre, so the replay files read well.
#pragma once

#include <cstdint>

#include "core/scenario.hpp"

namespace ef::track_tests {

int crossing_fleet_size(std::uint64_t seed);
double crossing_side(int vehicles);  // m
// The scenario's paths and vehicle block (default vehicle); `source` and `name` say the seed.
Scenario crossing_scenario(std::uint64_t seed);

}  // namespace ef::track_tests
