// The supervisor's rules (supervisor.hpp): the watchdog's two stages, the two tumble tests, the
// saturation flag.
#include "individual/control/supervisor.hpp"


namespace ef::control {

const char* to_string(SupervisorVerdict verdict) {
  switch (verdict) {
    case SupervisorVerdict::nominal: return "nominal";
    case SupervisorVerdict::holding: return "holding";
    case SupervisorVerdict::landing: return "landing";
    case SupervisorVerdict::cut: return "cut";
  }
  return "nominal";
}

void Supervisor::reset() {
  verdict_ = SupervisorVerdict::nominal;
  setpoint_age_ = 0.0;
  tilted_for_ = 0.0;
  saturated_for_ = 0.0;
  degraded_ = false;
}

SupervisorVerdict Supervisor::check(double dt, bool setpoint_received, double cos_tilt, bool thrust_saturated) {
  if (verdict_ == SupervisorVerdict::cut) return verdict_;

  // A larger tilt has a smaller cosine.
  tilted_for_ = cos_tilt < cos_tumble_ ? tilted_for_ + dt : 0.0;
  // Compared with a tolerance of a quarter step, so that "for 1 s" at 1 kHz is 1000 checks, not 1001.
  if (cos_tilt < cos_flip_ || tilted_for_ >= config_.tumble_time - 0.25 * dt) {
    verdict_ = SupervisorVerdict::cut;
    return verdict_;
  }

  saturated_for_ = thrust_saturated ? saturated_for_ + dt : 0.0;
  if (saturated_for_ >= config_.degraded_after - 0.25 * dt) degraded_ = true;

  if (verdict_ == SupervisorVerdict::landing) return verdict_;
  setpoint_age_ = setpoint_received ? 0.0 : setpoint_age_ + dt;
  if (setpoint_age_ >= config_.land_after - 0.25 * dt)
    verdict_ = SupervisorVerdict::landing;
  else if (setpoint_age_ >= config_.hold_after - 0.25 * dt)
    verdict_ = SupervisorVerdict::holding;
  else
    verdict_ = SupervisorVerdict::nominal;
  return verdict_;
}

}  // namespace ef::control
