// How much farther apart the safety filter keeps the vehicles when the scenario has faults (scenario.md,
// "Faults"), so that the true separation holds although each vehicle flies on what it measures and the air
// pushes it off its command. Added to AvoidanceConfig::margin (docs/avoidance.md, "Faults"):
//   noise       3 sqrt(2) position_noise       the relative error of two measurements, at 3 sigma
//   latency     latency * max_speed            how far a late measurement is behind, at full speed
//   turbulence  3 sqrt(2) (C / m) sigma_u / kp  the two vehicles' quasi-steady tracking errors under the
//                                              drag of the Dryden u (and v) component, at 3 sigma: the
//                                              position loop's stiffness kp balances a drag acceleration
//                                              (C / m) u (the turbulence is slow next to the loop)
//   gusts       (C / m) peak / kp              the same for the largest gust (it pushes every vehicle)
// Zero without faults, so a scenario without them flies exactly as before.
// In wind the filter's commands also get disturbance_speed to spare (AvoidanceConfig::disturbance_speed).
#pragma once

#include "core/scenario.hpp"
#include "individual/avoidance/avoidance_config.hpp"

namespace ef::sim {

double fault_margin(const Scenario& scenario);
// The drift a wind may add to a velocity command flown by the velocity loop alone (its horizontal
// integrators reset under the filter's commands): (C / m) (|mean| + 3 sqrt(2) sigma_u + largest gust) / kd.
// Zero in still air.
double disturbance_speed(const Scenario& scenario);
// `config` with fault_margin added to its margin (and to the passing layer's distance), and with
// disturbance_speed.
avoidance::AvoidanceConfig with_fault_margin(avoidance::AvoidanceConfig config, const Scenario& scenario);

}  // namespace ef::sim
