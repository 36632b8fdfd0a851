// Liveness watch of the Group System: a UAV sent to an event's slot that has come no closer to it for a
// bounded time is stalled (walled in by others, or held by the barrier in a jam). The monitor only
// detects; the Group System resolves (group_system.cpp: the free UAVs clear the stalled UAV's corridor).
#pragma once

#include <cstddef>
#include <vector>

namespace ef::dispatch {

struct ProgressConfig {
  double stall_time = 8.0;     // s without progress that make a stall
  double min_progress = 0.05;  // m: coming this much closer to the goal counts as progress
};

class ProgressMonitor {
 public:
  ProgressMonitor(std::size_t vehicles, ProgressConfig config = {});

  // The vehicle has a new goal at `time` (or stopped being watched): its clock starts again.
  void reset(std::size_t vehicle, double time);
  // The vehicle's distance to its goal at `time`. Returns true when this observation makes it stalled:
  // no progress by min_progress for stall_time since its best distance (the clock then starts again, so
  // a vehicle that stays stuck is reported once per stall_time).
  bool observe(std::size_t vehicle, double time, double distance_to_goal);

  const ProgressConfig& config() const { return config_; }

 private:
  struct Watch {
    bool active = false;
    double best = 0.0;   // the smallest distance seen, less min_progress steps
    double since = 0.0;  // when it last improved by min_progress
  };
  ProgressConfig config_;
  std::vector<Watch> watch_;
};

}  // namespace ef::dispatch
