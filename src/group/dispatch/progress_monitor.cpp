// The progress watch; see progress_monitor.hpp.
#include "group/dispatch/progress_monitor.hpp"

namespace ef::dispatch {

ProgressMonitor::ProgressMonitor(std::size_t vehicles, ProgressConfig config) : config_(config), watch_(vehicles) {}

void ProgressMonitor::reset(std::size_t vehicle, double time) { watch_[vehicle] = Watch{false, 0.0, time}; }

bool ProgressMonitor::observe(std::size_t vehicle, double time, double distance_to_goal) {
  Watch& w = watch_[vehicle];
  if (!w.active) {
    w = Watch{true, distance_to_goal, time};
    return false;
  }
  if (distance_to_goal <= w.best - config_.min_progress) {
    w.best = distance_to_goal;
    w.since = time;
    return false;
  }
  if (time - w.since < config_.stall_time) return false;
  w.best = distance_to_goal;
  w.since = time;
  return true;
}

}  // namespace ef::dispatch
