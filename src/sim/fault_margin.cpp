#include "sim/fault_margin.hpp"

#include <algorithm>
#include <cmath>

#include "individual/control/flight_stack.hpp"
#include "vehicle/quadcopter_params.hpp"
#include "vehicle/wind.hpp"

namespace ef::sim {

double fault_margin(const Scenario& sc) {
  double margin = 3.0 * std::sqrt(2.0) * sc.sensing.position_noise + sc.sensing.latency * sc.vehicle.max_speed;
  if (sc.wind.turbulence != Turbulence::none || !sc.wind.gusts.empty()) {
    const auto params = vehicle::model_by_name(sc.vehicle.model, sc.vehicle.layout);
    const double kp = control::default_gains(params).position.horizontal.kp;
    const double drag = std::max(params.drag.x(), params.drag.y()) / params.mass;  // 1/s
    const Vec3 horizontal(sc.wind.mean.x(), sc.wind.mean.y(), 0.0);
    const auto dryden = vehicle::dryden_parameters(sc.wind.turbulence, sc.domain.altitude, horizontal.norm());
    margin += 3.0 * std::sqrt(2.0) * drag * dryden.sigma_u / kp;
    double peak = 0.0;
    for (const Gust& g : sc.wind.gusts) peak = std::max(peak, g.speed);
    margin += drag * peak / kp;
  }
  return margin;
}

double disturbance_speed(const Scenario& sc) {
  const Vec3 mean(sc.wind.mean.x(), sc.wind.mean.y(), 0.0);
  if (sc.wind.turbulence == Turbulence::none && sc.wind.gusts.empty() && mean.norm() == 0.0) return 0.0;
  const auto params = vehicle::model_by_name(sc.vehicle.model, sc.vehicle.layout);
  const double kd = control::default_gains(params).position.horizontal.kd;
  const double drag = std::max(params.drag.x(), params.drag.y()) / params.mass;  // 1/s
  const auto dryden = vehicle::dryden_parameters(sc.wind.turbulence, sc.domain.altitude, mean.norm());
  double peak = 0.0;
  for (const Gust& g : sc.wind.gusts) peak = std::max(peak, g.speed);
  // The air speed the drag may see: the mean, 3 sigma of the horizontal turbulence, the largest gust.
  return drag * (mean.norm() + dryden.sigma_u + peak) / kd;
}

avoidance::AvoidanceConfig with_fault_margin(avoidance::AvoidanceConfig config, const Scenario& scenario) {
  const double extra = fault_margin(scenario);
  config.disturbance_speed = disturbance_speed(scenario);
  config.margin += extra;
  if (config.pass_distance > 0.0) config.pass_distance += extra;
  return config;
}

}  // namespace ef::sim
