// What collision avoidance adds to the fleet simulation (issue 3: at most 50 % for 100 UAVs). Both
// benchmarks fly the same 100 Crazyflie flight stacks, 1 ms per stack and iteration, towards goals on the
// far side of a 10 x 10 formation with 1 m spacing, so that neighbours meet; one of them runs the safety
// filter across the fleet at the position-loop rate (every 10th step), the other does not. `items_per_second`
// counts vehicle steps; compare the two rows of the same run (time per iteration = one fleet step).
#include <cmath>
#include <vector>

#include <benchmark/benchmark.h>

#include "baseline.hpp"

#include "individual/avoidance/safety_filter.hpp"
#include "individual/control/flight_stack.hpp"
#include "vehicle/quadcopter_params.hpp"

namespace {

using namespace ef;

constexpr int kFleet = 100;

struct Fleet {
  std::vector<control::FlightStack> stacks;
  std::vector<Vec3> goals;
  std::vector<VehicleState> states;
  std::vector<Setpoint> setpoints;
  avoidance::SafetyFilter filter{avoidance::AvoidanceConfig{}};
  long step = 0;
  long filter_calls = 0;
  long constrained = 0;  // set-points the barrier changed, summed over the filter calls

  Fleet() {
    const auto params = vehicle::crazyflie2();
    for (int i = 0; i < kFleet; ++i) {
      const Vec3 start(i % 10, i / 10, 1.0);
      stacks.emplace_back(params);
      stacks.back().reset_hover(start);
      goals.push_back(Vec3(9.0 - start.x(), 9.0 - start.y(), 1.0));  // through the middle of the formation
    }
    states.resize(kFleet);
    setpoints.resize(kFleet);
  }

  // One 1 ms step of the whole fleet; the go-to set-points (and the filter) at the position-loop rate.
  void advance(bool avoidance) {
    if (step % control::FlightStack::position_period == 0) {
      for (int i = 0; i < kFleet; ++i) {
        states[i] = stacks[i].state();
        const Vec3 offset = goals[i] - states[i].position;
        const double distance = offset.norm();
        Setpoint& sp = setpoints[i];
        sp = Setpoint{};
        sp.position = states[i].position;
        if (distance > 1e-6) sp.velocity = offset / distance * std::min(1.0, std::sqrt(2.0 * distance));
      }
      if (avoidance) {
        filter.filter(states, setpoints);
        ++filter_calls;
        constrained += static_cast<long>(filter.constrained());
      }
    }
    for (int i = 0; i < kFleet; ++i) stacks[i].step(setpoints[i]);
    ++step;
    // Start over every 20 s of simulated time, so that the benchmark keeps timing encounters.
    if (step == 20000) {
      const long calls = filter_calls, held = constrained;
      *this = Fleet();
      filter_calls = calls;
      constrained = held;
    }
  }
};

void run(benchmark::State& state, bool avoidance) {
  Fleet fleet;
  const ef::bench::LoopClock clock(false);
  for (auto _ : state) {
    fleet.advance(avoidance);
    benchmark::DoNotOptimize(fleet.stacks.front());
  }
  if (avoidance)
    ef::bench::report_vs(state, "fleet", "without", clock.per_iteration(state));
  else
    ef::bench::record_baseline("fleet", clock.per_iteration(state));
  state.SetItemsProcessed(state.iterations() * kFleet);
  // Sanity: the fleet is still flying (a landed or disarmed stack would make the step cheaper).
  int flying = 0;
  double speed = 0.0;
  for (const auto& s : fleet.stacks) {
    flying += s.mode() == control::FlightMode::flying;
    speed += s.state().velocity.norm() / kFleet;
  }
  state.counters["flying"] = flying;
  state.counters["mean_speed"] = speed;
  // Encounters: how many of the 100 set-points the barrier changed per filter call, on average.
  if (avoidance)
    state.counters["constrained"] =
        fleet.filter_calls > 0 ? static_cast<double>(fleet.constrained) / static_cast<double>(fleet.filter_calls) : 0.0;
}

// Baseline: the fleet without avoidance.
void BM_FleetStepWithoutAvoidance(benchmark::State& state) { run(state, false); }
// The same fleet with the safety filter.
void BM_FleetStepWithAvoidance(benchmark::State& state) { run(state, true); }

BENCHMARK(BM_FleetStepWithoutAvoidance)->MinTime(2.0);
BENCHMARK(BM_FleetStepWithAvoidance)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
