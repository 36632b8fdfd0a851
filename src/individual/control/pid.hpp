// One PID axis with the anti-windup the controllers share: conditional integration (the integrator holds
// while the output is saturated in the direction the error pushes) and a clamp on the integral term.
#pragma once

#include <algorithm>
#include <cmath>

namespace ef::control {

struct PidGains {
  double kp = 0.0;
  double ki = 0.0;
  double kd = 0.0;              // acts on the derivative of the measurement (no set-point kick)
  double integral_limit = 0.0;  // bound on |ki * integral| (output units); 0: no bound
  double integration_band = 0.0;  // integrate only while |error| <= band (0: always): large transients
                                  // are the proportional term's job, the integrator trims what remains
};

class PidAxis {
 public:
  PidAxis() = default;
  explicit PidAxis(const PidGains& gains) { set_gains(gains); }

  void reset() {
    integral_ = 0.0;
    has_previous_ = false;
  }

  // error = set-point - measurement. `error_rate` is the time derivative of the error when the caller
  // knows it (e.g. velocity error in a position loop); pass NaN to difference the measurement instead.
  // `saturated_high` / `saturated_low`: the downstream output hit its upper / lower limit on the
  // previous update; integration that would push further into that limit is skipped.
  double update(double error, double measurement, double error_rate, double dt, bool saturated_high = false,
                bool saturated_low = false) {
    double derivative = 0.0;
    if (!std::isnan(error_rate)) {
      derivative = error_rate;
    } else if (has_previous_ && dt > 0.0) {
      derivative = -(measurement - previous_measurement_) / dt;
    }
    previous_measurement_ = measurement;
    has_previous_ = true;

    if (gains_.ki > 0.0) {
      const bool push_high = error > 0.0;
      const bool outside = gains_.integration_band > 0.0 && std::abs(error) > gains_.integration_band;
      const bool blocked = outside || (push_high && saturated_high) || (!push_high && saturated_low);
      if (!blocked) integral_ += error * dt;
      if (gains_.integral_limit > 0.0) integral_ = std::clamp(integral_, -bound_, bound_);
    }
    return gains_.kp * error + gains_.ki * integral_ + gains_.kd * derivative;
  }

  double integral_term() const { return gains_.ki * integral_; }
  const PidGains& gains() const { return gains_; }
  void set_gains(const PidGains& gains) {
    gains_ = gains;
    bound_ = gains.ki > 0.0 ? gains.integral_limit / gains.ki : 0.0;
  }

 private:
  PidGains gains_;
  double bound_ = 0.0;  // integral_limit / ki: the bound on the integral itself, worked out once
  double integral_ = 0.0;
  double previous_measurement_ = 0.0;
  bool has_previous_ = false;
};

}  // namespace ef::control
