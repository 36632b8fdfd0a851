// Ratios to a baseline measured in the same run (each benchmark here compares against one): the baseline
// variant records its time per iteration under a key, and each variant of the same key that runs after it
// prints the counter `time_vs_<baseline>`, its time over the baseline's (below 1: faster; 0.5: twice as
// fast). The times are taken here, around the benchmark's loop, on the clock the benchmark reports:
// wall time for those that use real time, this thread's CPU time for the others. Register the baseline
// before its variants (benchmarks run in registration order).
#pragma once

#include <time.h>

#include <chrono>
#include <map>
#include <string>

#include <benchmark/benchmark.h>

namespace ef::bench {

class LoopClock {
 public:
  explicit LoopClock(bool wall) : wall_(wall), start_(now()) {}
  // Seconds per iteration since construction.
  double per_iteration(const benchmark::State& state) const {
    return state.iterations() > 0 ? (now() - start_) / static_cast<double>(state.iterations()) : 0.0;
  }

 private:
  double now() const {
    if (wall_) return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  }
  bool wall_;
  double start_;
};

inline std::map<std::string, double>& baseline_times() {
  static std::map<std::string, double> times;
  return times;
}

// The baseline's seconds per iteration for `key` (the last run of it, with repetitions).
inline void record_baseline(const std::string& key, double seconds) { baseline_times()[key] = seconds; }

// `time_vs_<baseline>` = seconds / the baseline's, where the baseline of `key` has run.
inline void report_vs(benchmark::State& state, const std::string& key, const std::string& baseline, double seconds) {
  const auto it = baseline_times().find(key);
  if (it != baseline_times().end() && it->second > 0.0) state.counters["time_vs_" + baseline] = seconds / it->second;
}

}  // namespace ef::bench
