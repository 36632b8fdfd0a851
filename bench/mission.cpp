// The whole mission's speed: 100 UAVs on a 200 x 200 grid, M = 3, Poisson events, everything included
// (dynamics, control, avoidance, planning, re-coverage), against the dynamics-only floor of the same
// fleet in the same run; and one re-coverage call warm-started against a cold multi-start optimisation.
// The simulated span is the first benchmark argument (issue 14's target: 3600 s at >= 50x real time on one
// thread, >= 100x on two), the threads that step the flight stacks the second: the 1-thread run is the
// baseline of the others (counter speedup_vs_1_thread: its wall time over theirs).
// BM_Mission1000 is the scale case of issue 14: 1000 UAVs on 1000 x 1000 cells, M = 3, 20 s here and
// 600 s (ten simulated minutes) as its long size, with each block's time and the peak resident memory.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <ctime>
#include <map>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "scenario/load_scenario.hpp"
#include "group/coverage/optimiser.hpp"
#include "individual/control/flight_stack.hpp"
#include "sim/mission.hpp"
#include "group/coverage/coarsen.hpp"
#include "vehicle/quadcopter_params.hpp"

namespace {

// CPU time of this thread (s): on a shared machine the wall clock counts other people's work too, and
// the target is "on one core".
double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// CPU time of the whole process (s): every thread of the pool (core/parallel.hpp) counted.
double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The 1-thread runs' wall time inside advance() (s), by fleet and span: the baseline of the others.
std::map<std::pair<std::string, long>, double>& one_thread_wall() {
  static std::map<std::pair<std::string, long>, double> walls;
  return walls;
}

// The benchmarks' fleets: a square of `side` m in `cells` a side, one uniform level and two Gaussian hot
// spots (for events needing 2 and 3 UAVs), Poisson events for an hour, starts on a square lattice.
struct FleetSpec {
  const char* name;
  int uavs;
  double side;
  int cells;
  double rates[3];            // per level, events per second
  double hot2[2], hot3[2];    // the hot spots' means
  double sigma;               // their spread
  int per_row;                // starts: per_row a row, from (first, first), pitch apart
  double first, pitch;
};

ef::Scenario fleet(const FleetSpec& f) {
  std::string text = fmt::format(R"(version: 1
name: {}
seed: 7
domain: {{bounds: [[0, {}], [0, {}]], cells: [{}, {}]}}
demand:
  - {{uavs: 1, rate: {}, density: uniform}}
  - {{uavs: 2, rate: {}, density: {{gaussians: [{{mean: [{}, {}], sigma: [{}, {}], weight: 1.0}}]}}}}
  - {{uavs: 3, rate: {}, density: {{gaussians: [{{mean: [{}, {}], sigma: [{}, {}], weight: 1.0}}]}}}}
service_time: 20
events: {{poisson: {{until: 3600}}}}
fleet:
  vehicles:
)",
                                 f.name, f.side, f.side, f.cells, f.cells, f.rates[0], f.rates[1], f.hot2[0], f.hot2[1],
                                 f.sigma, f.sigma, f.rates[2], f.hot3[0], f.hot3[1], f.sigma, f.sigma);
  for (int i = 0; i < f.uavs; ++i)
    text += fmt::format("    - {{id: uav{}, start: [{:.2f}, {:.2f}]}}\n", i + 1, f.first + (i % f.per_row) * f.pitch,
                        f.first + (i / f.per_row) * f.pitch);
  return ef::parse_scenario(text, std::string(f.name) + ".yaml", ".");
}

ef::Scenario fleet100() { return fleet({"fleet100", 100, 50, 200, {0.06, 0.03, 0.01}, {15, 35}, {35, 15}, 8, 10, 1, 4.8}); }

// 1000 UAVs, 1000 x 1000 cells of 0.25 m (250 m a side), the same three levels with ten times the
// rates, starts on a 7.7 m lattice.
ef::Scenario fleet1000() {
  return fleet({"fleet1000", 1000, 250, 1000, {0.6, 0.3, 0.1}, {75, 175}, {175, 75}, 40, 32, 4, 7.7});
}

// One mission over the benchmark's span on range(1) threads, with the mission's own clock per block.
void run_mission(benchmark::State& state, const ef::Scenario& sc) {
  const double span = static_cast<double>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  for (auto _ : state) {
    const double cpu0 = thread_cpu_seconds(), process0 = process_cpu_seconds();
    ef::sim::MissionOptions options;
    options.record_trajectory = false;
    options.duration = span;
    options.threads = threads;
    ef::sim::Mission mission(sc, options);
    while (!mission.finished()) mission.advance(10.0);
    const double cpu = thread_cpu_seconds() - cpu0, process_cpu = process_cpu_seconds() - process0;
    const auto t = mission.block_times();
    const auto m = mission.metrics();
    state.counters["real_time_factor"] = m.real_time_factor;  // simulated s per wall s inside advance()
    state.counters["cpu_real_time_factor"] = span / cpu;     // simulated s per CPU s of this thread, construction included
    state.counters["cpu_s"] = cpu;                           // this thread's
    state.counters["process_cpu_s"] = process_cpu;           // every thread's (the pool's workers too)
    state.counters["wall_s"] = t.total;                      // inside advance()
    auto& baseline = one_thread_wall();
    const auto key = std::make_pair(sc.name, static_cast<long>(span));
    if (threads == 1) baseline[key] = t.total;
    else if (baseline.count(key) && t.total > 0.0) state.counters["speedup_vs_1_thread"] = baseline[key] / t.total;
    state.counters["dynamics_s"] = t.dynamics;
    state.counters["following_s"] = t.following;
    state.counters["avoidance_s"] = t.avoidance;
    state.counters["planning_s"] = t.planning;
    state.counters["coverage_s"] = t.coverage;
    state.counters["dispatch_s"] = t.dispatch;
    state.counters["metrics_s"] = t.metrics;
    state.counters["recoverage_ms_per_call"] = t.recoverage_calls ? 1e3 * t.recoverage / t.recoverage_calls : 0.0;
    state.counters["recoverage_calls"] = t.recoverage_calls;
    state.counters["served"] = m.served;
    state.counters["generated"] = m.generated;
    state.counters["mean_wait_s"] = m.mean_waiting_time;
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  state.counters["peak_rss_mb"] = static_cast<double>(usage.ru_maxrss) / 1024.0;  // the whole process so far
}

void BM_Mission100(benchmark::State& state) { run_mission(state, fleet100()); }
BENCHMARK(BM_Mission100)
    ->ArgNames({"", "threads"})
    ->Args({60, 1})
    ->Args({60, 2})
    ->Args({3600, 1})
    ->Args({3600, 2})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

void BM_Mission1000(benchmark::State& state) { run_mission(state, fleet1000()); }
BENCHMARK(BM_Mission1000)
    ->ArgNames({"", "threads"})
    ->Args({20, 1})
    ->Args({20, 2})
    ->Args({600, 1})
    ->Args({600, 2})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

// Baseline: the same 100 flight stacks hovering, nothing else: the floor of any full-dynamics fleet.
void BM_DynamicsOnly100(benchmark::State& state) {
  std::vector<ef::control::FlightStack> fleet;
  for (int i = 0; i < 100; ++i) {
    fleet.emplace_back(ef::vehicle::crazyflie2());
    fleet.back().reset_hover(ef::Vec3(i, 0, 1));
  }
  ef::Setpoint sp;
  for (auto _ : state)
    for (auto& f : fleet) {
      sp.position = f.state().position;
      f.step(sp);
    }
  state.counters["real_time_factor"] =
      benchmark::Counter(0.001, benchmark::Counter::kIsIterationInvariantRate);  // simulated s per wall s
}
BENCHMARK(BM_DynamicsOnly100);

// Re-coverage after one UAV leaves, on the coarse grid the mission runs it on (group/coverage/coarsen.hpp,
// 200 x 200 -> 50 x 50): one warm-started batch of 4 iterations (what the mission runs per group tick)
// against a cold optimisation from the starts; squared (the scenario's cost) and travel_time, and the
// warm travel_time batch on the full 200 x 200 grid. Counters: the cost reached, relative to the warm start's
// converged optimum (1 = as good).
void BM_Recoverage(benchmark::State& state, bool warm, ef::CostKind kind, bool coarse = true) {
  const auto sc = fleet100();
  auto problem = coarse ? ef::coverage::coarsen(ef::coverage::make_coverage_problem(sc)) : ef::coverage::make_coverage_problem(sc);
  problem.cost = kind;
  problem.speeds.clear();  // speeds unused by squared, all 1 for travel_time; one UAV leaves below
  std::vector<ef::Vec3> starts;
  for (const auto& v : sc.vehicles) starts.push_back(v.start);
  ef::coverage::OptimiserOptions opt;
  opt.starts = 1;
  opt.max_iterations = 100;
  auto optimum = ef::coverage::optimise_coverage(problem, starts, opt).positions;
  optimum.pop_back();  // one UAV dispatched
  starts.pop_back();
  ef::coverage::OptimiserOptions converge;
  converge.starts = 1;
  converge.max_iterations = 200;
  const double best = ef::coverage::descend_coverage(problem, optimum, converge).cost;
  ef::coverage::OptimiserOptions batch;
  batch.starts = 1;
  batch.max_iterations = warm ? 4 : 100;
  double cost = 0.0;
  for (auto _ : state) {
    auto r = ef::coverage::descend_coverage(problem, warm ? optimum : starts, batch);
    // The whole result, not r.cost: Google Benchmark 1.7's DoNotOptimize on a lone double uses an asm
    // constraint that lets GCC hand it a general register, which garbled the printed cost before.
    benchmark::DoNotOptimize(r);
    cost = r.cost;
  }
  state.counters["cells"] = static_cast<double>(problem.grid.size());
  state.counters["cost_vs_converged"] = best > 0.0 ? cost / best : 0.0;
}
BENCHMARK_CAPTURE(BM_Recoverage, warm_batch, true, ef::CostKind::squared)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Recoverage, cold, false, ef::CostKind::squared)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Recoverage, warm_batch_travel_time, true, ef::CostKind::travel_time)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Recoverage, cold_travel_time, false, ef::CostKind::travel_time)->Unit(benchmark::kMillisecond);
// The same warm batch on the scenario's own 200 x 200 grid.
BENCHMARK_CAPTURE(BM_Recoverage, warm_batch_travel_time_200x200, true, ef::CostKind::travel_time, false)
    ->Unit(benchmark::kMillisecond);

}  // namespace
BENCHMARK_MAIN();
