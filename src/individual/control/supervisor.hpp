// The on-board supervisor of one vehicle, shaped like the Crazyflie firmware's: a set-point watchdog
// (commander.h: COMMANDER_WDT_TIMEOUT_STABILIZE 500 ms, COMMANDER_WDT_TIMEOUT_SHUTDOWN 2000 ms), tumble
// detection (supervisor.c, isTumbledCheck: tilted beyond 60 degrees for 1 s, or upside down) and a
// thrust-saturation flag. It decides; the flight stack carries out what it decides.
#pragma once

#include <cmath>
#include <cstdint>

namespace ef::control {

struct SupervisorConfig {
  // Without a new set-point for this long the vehicle holds where it is (the firmware levels its attitude
  // at this point; holding the position is the same intent for a vehicle with a position estimate).
  double hold_after = 0.5;  // s
  // ... and for this long it lands (the firmware stops its motors here; a vehicle that knows its position
  // can come down under control instead of falling).
  double land_after = 2.0;  // s
  double tumble_tilt = 1.0471975511965976;  // rad (60 degrees): tilted beyond it ...
  double tumble_time = 1.0;                 // s ... for this long is a tumble
  double flip_tilt = 1.5707963267948966;    // rad (90 degrees): beyond it is a tumble at once
  // Collective thrust held at its upper limit for this long marks the vehicle degraded: it can no longer
  // follow what it is asked (a weak rotor, a payload), though the integrators do not wind up.
  double degraded_after = 0.5;  // s
};

enum class SupervisorVerdict : std::uint8_t {
  nominal,  // fly the set-points
  holding,  // the watchdog: no set-point for hold_after; hold the position
  landing,  // the watchdog: no set-point for land_after; land where it is
  cut       // tumbled: motors stopped, as the firmware does (a crash; it does not fly again by itself)
};

const char* to_string(SupervisorVerdict verdict);

class Supervisor {
 public:
  Supervisor() = default;
  explicit Supervisor(const SupervisorConfig& config)
      : config_(config), cos_tumble_(std::cos(config.tumble_tilt)), cos_flip_(std::cos(config.flip_tilt)) {}

  // One check, every `dt` seconds. `setpoint_received`: a new set-point reached the vehicle since the
  // last check. `cos_tilt`: the cosine of the angle between the body z axis and the vertical, R(2, 2) of
  // the attitude (the firmware reads the same from its accelerometer's z, about cos(tilt) g when not
  // accelerating). `thrust_saturated`: the collective thrust is at its upper limit. Returns the verdict,
  // which never goes back from landing or cut (only reset() clears them).
  SupervisorVerdict check(double dt, bool setpoint_received, double cos_tilt, bool thrust_saturated);

  // A fresh start (take-off after a landing, a new mission).
  void reset();

  SupervisorVerdict verdict() const { return verdict_; }
  bool degraded() const { return degraded_; }
  // Seconds since the last set-point, and of the present tilt beyond tumble_tilt.
  double setpoint_age() const { return setpoint_age_; }
  double tilted_for() const { return tilted_for_; }
  const SupervisorConfig& config() const { return config_; }

 private:
  SupervisorConfig config_;
  double cos_tumble_ = 0.5;  // cos(tumble_tilt), cos(flip_tilt): the tests compare cosines
  double cos_flip_ = 0.0;
  SupervisorVerdict verdict_ = SupervisorVerdict::nominal;
  double setpoint_age_ = 0.0;
  double tilted_for_ = 0.0;
  double saturated_for_ = 0.0;
  bool degraded_ = false;
};

}  // namespace ef::control
