// One vehicle step = 1 ms of simulated time: RK4 dynamics, the 500 Hz attitude/rate loop and the 100 Hz
// position loop. Baseline in the same run: the same model integrated by a generic RK4 over dynamic-size
// Eigen::VectorXd through std::function (the usual textbook integrator). Allocations are counted by
// replacing the global operator new.
// GCC pairs the replaced operator new with std::free and warns although the pair is matched here.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <new>
#include <vector>

#include <benchmark/benchmark.h>
#include <Eigen/Core>

#include "baseline.hpp"
#include "core/rng.hpp"
#include "individual/control/flight_stack.hpp"
#include "vehicle/mixer_batch.hpp"
#include "vehicle/quadcopter.hpp"
#include "vehicle/quadcopter_batch.hpp"

namespace {
std::atomic<long> allocations{0};
}

void* operator new(std::size_t n) {
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

// Eigen's dynamic-size vectors allocate through malloc, not operator new: count those too (glibc; not
// under the sanitizers, which own malloc).
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* malloc(std::size_t n) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
#endif

namespace {

using ef::Vec3;
using namespace ef;

// A 1 m/s Lissajous reference, precomputed so that the benchmark times the vehicle, not std::sin.
std::vector<Setpoint> lissajous(int n) {
  std::vector<Setpoint> out(n);
  for (int k = 0; k < n; ++k) {
    const double t = k * 1e-3;
    out[k].position = Vec3(1.2 * std::sin(0.5 * t), 0.8 * std::sin(t), 1.0);
    out[k].velocity = Vec3(0.6 * std::cos(0.5 * t), 0.8 * std::cos(t), 0.0);
    out[k].acceleration = Vec3(-0.3 * std::sin(0.5 * t), -0.8 * std::sin(t), 0.0);
  }
  return out;
}

// Work: one FlightStack::step per iteration (1 ms simulated), cycling a 20 s reference.
void BM_FlightStackStep(benchmark::State& state) {
  const std::vector<Setpoint> ref = lissajous(20000);
  control::FlightStack fs(vehicle::crazyflie2());
  fs.reset_hover(ref[0].position);
  std::size_t k = 0;
  const long before = allocations.load();
  for (auto _ : state) {
    fs.step(ref[k]);
    if (++k == ref.size()) {
      k = 0;
      fs.reset_hover(ref[0].position);
    }
    benchmark::DoNotOptimize(fs);
  }
  state.counters["allocs_per_step"] =
      static_cast<double>(allocations.load() - before) / static_cast<double>(state.iterations());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FlightStackStep);

// Work: the dynamics alone, one 1 ms RK4 step of the fixed-size model per iteration.
void BM_DynamicsFixedRK4(benchmark::State& state) {
  vehicle::Quadcopter quad(vehicle::crazyflie2());
  quad.reset_hover(Vec3(0, 0, 1));
  const vehicle::RotorVector command = vehicle::RotorVector::Constant(quad.params().hover_rotor_speed() * 1.0001);
  const vehicle::QuadcopterStateVector start = quad.state_vector();
  int k = 0;
  const long before = allocations.load();
  const ef::bench::LoopClock clock(false);
  for (auto _ : state) {
    quad.step(command, 1e-3);
    if (++k == 20000) {
      k = 0;
      quad.set_state_vector(start);
    }
    benchmark::DoNotOptimize(quad);
  }
  state.counters["allocs_per_step"] =
      static_cast<double>(allocations.load() - before) / static_cast<double>(state.iterations());
  state.SetItemsProcessed(state.iterations());
  ef::bench::report_vs(state, "rk4", "generic", clock.per_iteration(state));
}

// Baseline: the same derivative, integrated by a generic RK4 over Eigen::VectorXd via std::function.
Eigen::VectorXd rk4_generic(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                            const Eigen::VectorXd& x, double h) {
  const Eigen::VectorXd k1 = f(x);
  const Eigen::VectorXd k2 = f(x + 0.5 * h * k1);
  const Eigen::VectorXd k3 = f(x + 0.5 * h * k2);
  const Eigen::VectorXd k4 = f(x + h * k3);
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

void BM_DynamicsGenericVectorXdRK4(benchmark::State& state) {
  vehicle::Quadcopter quad(vehicle::crazyflie2());
  quad.reset_hover(Vec3(0, 0, 1));
  const vehicle::RotorVector command = vehicle::RotorVector::Constant(quad.params().hover_rotor_speed() * 1.0001);
  const std::function<Eigen::VectorXd(const Eigen::VectorXd&)> f = [&](const Eigen::VectorXd& x) {
    const vehicle::QuadcopterStateVector fixed = x;
    return Eigen::VectorXd(quad.derivative(fixed, command));
  };
  const Eigen::VectorXd start = quad.state_vector();
  Eigen::VectorXd x = start;
  int k = 0;
  const long before = allocations.load();
  const ef::bench::LoopClock clock(false);
  for (auto _ : state) {
    x = rk4_generic(f, x, 1e-3);
    x.segment<4>(vehicle::StateIndex::quaternion).normalize();
    if (++k == 20000) {
      k = 0;
      x = start;
    }
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["allocs_per_step"] =
      static_cast<double>(allocations.load() - before) / static_cast<double>(state.iterations());
  state.SetItemsProcessed(state.iterations());
  ef::bench::record_baseline("rk4", clock.per_iteration(state));
}
BENCHMARK(BM_DynamicsGenericVectorXdRK4);
BENCHMARK(BM_DynamicsFixedRK4);  // after its baseline (time_vs_generic)

// The fleet benchmarks' counters: allocations and seconds per vehicle step (printed with its SI prefix:
// 45n = 45 ns), n vehicles stepped per iteration since the allocation count `before`.
void report_fleet(benchmark::State& state, std::size_t n, long before) {
  const double steps = static_cast<double>(n) * static_cast<double>(state.iterations());
  state.counters["allocs_per_step"] = static_cast<double>(allocations.load() - before) / steps;
  state.counters["per_vehicle_step"] = benchmark::Counter(steps, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetItemsProcessed(state.iterations() * static_cast<long>(n));
}

// Work: the dynamics of a fleet of 100 vehicles, one 1 ms RK4 step each per iteration: arg 0 steps
// them one by one (Quadcopter::step), arg 1 four at a time (step_quadcopters in AVX2 lanes, the
// baseline of arg 2), arg 2 in the SSE2 register pairs of the x86-64 baseline; the same result.
// arg 1: the lanes the mission uses (AVX2 where the processor has them), arg 2: the SSE2 ones.
vehicle::BatchLanes lanes_of(benchmark::State& state) {
  if (state.range(0) == 2) {
    state.SetLabel("sse2");
    return vehicle::BatchLanes::sse2;
  }
  if (state.range(0) == 1) state.SetLabel(vehicle::batch_lanes_available(vehicle::BatchLanes::avx2) ? "avx2" : "sse2");
  return vehicle::BatchLanes::automatic;
}

void BM_FleetDynamicsRK4(benchmark::State& state) {
  const std::size_t n = 100;
  std::vector<vehicle::Quadcopter> fleet;
  Rng rng(5);
  for (std::size_t k = 0; k < n; ++k) {
    fleet.emplace_back(vehicle::crazyflie2());
    fleet.back().reset_hover(Vec3(rng.uniform(0, 50), rng.uniform(0, 50), 1.0));
  }
  std::vector<vehicle::QuadcopterStateVector> start;
  for (const auto& q : fleet) start.push_back(q.state_vector());
  std::vector<vehicle::RotorVector> commands(n);
  for (auto& c : commands)
    for (int i = 0; i < 4; ++i) c[i] = fleet[0].params().hover_rotor_speed() * rng.uniform(0.999, 1.001);
  std::vector<vehicle::Quadcopter*> quads;
  std::vector<const vehicle::RotorVector*> command_ptrs;
  for (std::size_t k = 0; k < n; ++k) {
    quads.push_back(&fleet[k]);
    command_ptrs.push_back(&commands[k]);
  }
  const bool batched = state.range(0) != 0;
  const vehicle::BatchLanes lanes = lanes_of(state);
  int steps = 0;
  const long before = allocations.load();
  const ef::bench::LoopClock clock(false);
  for (auto _ : state) {
    if (batched)
      vehicle::step_quadcopters(quads.data(), command_ptrs.data(), n, 1e-3, lanes);
    else
      for (std::size_t k = 0; k < n; ++k) fleet[k].step(commands[k], 1e-3);
    if (++steps == 5000) {
      steps = 0;
      for (std::size_t k = 0; k < n; ++k) fleet[k].set_state_vector(start[k]);
    }
    benchmark::DoNotOptimize(fleet.data());
  }
  report_fleet(state, n, before);  // before the ratios: they allocate their keys
  if (batched)
    ef::bench::report_vs(state, "fleet_rk4", "one_by_one", clock.per_iteration(state));
  else
    ef::bench::record_baseline("fleet_rk4", clock.per_iteration(state));
}
BENCHMARK(BM_FleetDynamicsRK4)->ArgName("batched")->Arg(0)->Arg(1)->Arg(2);

// Work: a fleet of 100 flight stacks (controllers and dynamics), one 1 ms step each per iteration,
// flying a lissajous reference each from its own phase: arg 0 steps them one by one
// (FlightStack::step), arg 1 runs the control loops one by one and the mixers and the physics four at a
// time (begin_step mixing later, mix_wrenches and step_quadcopters in AVX2 lanes as the mission does,
// end_step), arg 2 the same with the SSE2 lanes, arg 3 (the previous tree's form, the baseline of arg 1)
// only the physics four at a time, in AVX2 lanes; the same result.
void BM_FleetFlightStacks(benchmark::State& state) {
  const std::size_t n = 100;
  const std::vector<Setpoint> ref = lissajous(20000);
  std::vector<control::FlightStack> fleet;
  fleet.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    fleet.emplace_back(vehicle::crazyflie2());
    fleet.back().reset_hover(ref[(k * 197) % ref.size()].position);
  }
  std::vector<vehicle::Quadcopter*> quads;
  std::vector<const vehicle::RotorVector*> commands;
  std::vector<std::size_t> stepped;
  std::vector<const vehicle::Quadcopter*> mixing;
  std::vector<const vehicle::Wrench*> wrenches;
  std::vector<vehicle::MixerOutput*> mixes;
  quads.reserve(n);
  commands.reserve(n);
  stepped.reserve(n);
  mixing.reserve(n);
  wrenches.reserve(n);
  mixes.reserve(n);
  const bool batched = state.range(0) != 0;
  const bool mix_later = state.range(0) == 1 || state.range(0) == 2;
  const vehicle::BatchLanes lanes = state.range(0) == 3 ? vehicle::BatchLanes::automatic : lanes_of(state);
  if (state.range(0) == 3) state.SetLabel("physics only");
  std::size_t t = 0;
  const long before = allocations.load();
  const ef::bench::LoopClock clock(false);
  for (auto _ : state) {
    if (batched) {
      quads.clear();
      commands.clear();
      stepped.clear();
      mixing.clear();
      wrenches.clear();
      mixes.clear();
      for (std::size_t k = 0; k < n; ++k)
        if (fleet[k].begin_step(ref[(t + k * 197) % ref.size()], mix_later)) {
          if (const vehicle::Wrench* w = fleet[k].pending_wrench()) {
            mixing.push_back(&fleet[k].quadcopter());
            wrenches.push_back(w);
            mixes.push_back(&fleet[k].mix_output());
          }
          quads.push_back(&fleet[k].physics());
          commands.push_back(&fleet[k].rotor_command());
          stepped.push_back(k);
        }
      vehicle::mix_wrenches(mixing.data(), wrenches.data(), mixes.data(), mixing.size(), lanes);
      vehicle::step_quadcopters(quads.data(), commands.data(), quads.size(), control::FlightStack::step_seconds, lanes);
      for (const std::size_t k : stepped) fleet[k].end_step();
    } else {
      for (std::size_t k = 0; k < n; ++k) fleet[k].step(ref[(t + k * 197) % ref.size()]);
    }
    if (++t == ref.size()) t = 0;
    benchmark::DoNotOptimize(fleet.data());
  }
  const double seconds = clock.per_iteration(state);
  report_fleet(state, n, before);  // before the ratios: they allocate their keys
  if (state.range(0) == 0) {
    ef::bench::record_baseline("stacks", seconds);
  } else {
    ef::bench::report_vs(state, "stacks", "one_by_one", seconds);
    if (state.range(0) == 3)
      ef::bench::record_baseline("stacks_physics_only", seconds);
    else
      ef::bench::report_vs(state, "stacks_physics_only", "physics_only", seconds);
  }
}
// The baselines (0, 3) first.
BENCHMARK(BM_FleetFlightStacks)->ArgName("batched")->Arg(0)->Arg(3)->Arg(1)->Arg(2);

}  // namespace

BENCHMARK_MAIN();
