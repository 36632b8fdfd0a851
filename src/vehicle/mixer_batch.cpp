// Mixer::mix for four vehicles at once (see mixer_batch.hpp). The lane code mirrors Mixer::mix operation
// by operation, with no fused multiply-add, so that each lane rounds as the scalar mixer does.
#include "vehicle/mixer_batch.hpp"

#include <cmath>
#include <cstdint>

#include "core/cpu_features.hpp"
#include "vehicle/lanes.hpp"

// The lane helpers below take and return whole registers; each is inlined into the function that
// runs the lanes (run_sse2, run_avx2), so no call passes one across the ABI the warning is about.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace ef::vehicle {

namespace {

using lanes::V;
using M = std::int64_t __attribute__((vector_size(32)));    // a lane-wise comparison's result

// The mixer constants of four lanes, kept while the lanes' models (model_id.hpp) stay the same.
struct MixerModel {
  std::uint32_t id[4] = {0, 0, 0, 0};
  bool filled = false;
  V inverse[16], allocation[16];  // row r, column c at 4 r + c
  V thrust_coefficient, min_thrust, max_thrust;

  static const Quadcopter& lane(const Quadcopter* const* q, int count, int l) { return *q[l < count ? l : count - 1]; }
  bool holds(const Quadcopter* const* q, int count) const {
    if (!filled) return false;
    for (int l = 0; l < 4; ++l)
      if (lane(q, count, l).model() != id[l]) return false;
    return true;
  }
  void gather(const Quadcopter* const* q, int count) {
    for (int l = 0; l < 4; ++l) {
      const Quadcopter& quad = lane(q, count, l);
      const Mixer& mixer = quad.mixer();
      id[l] = quad.model();
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) {
          inverse[4 * r + c][l] = mixer.inverse()(r, c);
          allocation[4 * r + c][l] = mixer.allocation()(r, c);
        }
      thrust_coefficient[l] = mixer.thrust_coefficient();
      min_thrust[l] = mixer.min_thrust();
      max_thrust[l] = mixer.max_thrust();
    }
    filled = true;
  }
};

struct MixerLanes {
  V wrench[4];
  V rotor_speed[4], achieved[4];
  M thrust_limited, torque_limited;

  void gather(const Wrench* const* w, int count) {
    for (int l = 0; l < 4; ++l)
      for (int i = 0; i < 4; ++i) wrench[i][l] = (*w[l < count ? l : count - 1])[i];
  }
  // The same moves in 4 x 4 blocks of AVX2 registers.
  __attribute__((target("avx2"))) void gather_avx2(const Wrench* const* w, int count) {
    const double* row[4];
    for (int l = 0; l < 4; ++l) row[l] = w[l < count ? l : count - 1]->data();
    lanes::rows_to_lanes(row, 0, wrench);
  }
  __attribute__((target("avx2"))) void scatter_avx2(MixerOutput* const* out, int count) const {
    double* speed[4];
    double* wrench_out[4];
    for (int l = 0; l < count; ++l) {
      speed[l] = out[l]->rotor_speed.data();
      wrench_out[l] = out[l]->achieved.data();
    }
    lanes::lanes_to_rows(rotor_speed, speed, 0, count);
    lanes::lanes_to_rows(achieved, wrench_out, 0, count);
    for (int l = 0; l < count; ++l) {
      out[l]->thrust_limited = thrust_limited[l] != 0;
      out[l]->torque_limited = torque_limited[l] != 0;
    }
  }
  void scatter(MixerOutput* const* out, int count) const {
    for (int l = 0; l < count; ++l) {
      for (int i = 0; i < 4; ++i) {
        out[l]->rotor_speed[i] = rotor_speed[i][l];
        out[l]->achieved[i] = achieved[i][l];
      }
      out[l]->thrust_limited = thrust_limited[l] != 0;
      out[l]->torque_limited = torque_limited[l] != 0;
    }
  }

  // Mixer::mix, lane by lane.
  __attribute__((always_inline)) inline void mix(const MixerModel& m) {
    // std::max and std::min, lane by lane (Eigen's pmax and pmin, and so its maxCoeff, cwiseMax and
    // .max(0.0), return these; they differ from a plain maximum only in which zero of two they keep).
    // Inlined even without optimisation, so that no call passes a register across targets' ABIs.
    const auto maximum = [](auto a, auto b) __attribute__((always_inline)) { return a < b ? b : a; };
    const auto minimum = [](auto a, auto b) __attribute__((always_inline)) { return b < a ? b : a; };
    const auto abs = [](auto v) __attribute__((always_inline)) { return v < 0.0 ? -v : v; };
    V f[4];
    for (int r = 0; r < 4; ++r) {
      const V* a = m.inverse + 4 * r;
      f[r] = a[0] * wrench[0] + a[1] * wrench[1] + a[2] * wrench[2] + a[3] * wrench[3];
    }
    // Eigen's maxCoeff and minCoeff over four: lanes (0, 2) and (1, 3) first, then the two.
    const V hi = maximum(maximum(f[0], f[2]), maximum(f[1], f[3]));
    const V lo = minimum(minimum(f[0], f[2]), minimum(f[1], f[3]));
    const M shift = (hi - lo) <= (m.max_thrust - m.min_thrust);
    // Within the range: a common shift down, then up (each by the extreme found before either).
    const M down = hi > m.max_thrust, up = lo < m.min_thrust;
    const V by_down = hi - m.max_thrust, by_up = m.min_thrust - lo;
    // Beyond it: centred on the requested thrust as far as possible, then clipped.
    const V mid = 0.5 * (hi + lo);
    const V target_mid = mid < m.min_thrust ? m.min_thrust : (m.max_thrust < mid ? m.max_thrust : mid);
    const V by_centre = target_mid - mid;
    for (int i = 0; i < 4; ++i) {
      V within = f[i];
      within = down ? within - by_down : within;
      within = up ? within + by_up : within;
      const V beyond = minimum(maximum(f[i] + by_centre, m.min_thrust), m.max_thrust);
      f[i] = shift ? within : beyond;
    }
    for (int i = 0; i < 4; ++i) {
      const V s = maximum(f[i] / m.thrust_coefficient, V{} + 0.0);
      for (int l = 0; l < 4; ++l) rotor_speed[i][l] = std::sqrt(s[l]);
    }
    for (int r = 0; r < 4; ++r) {
      const V* a = m.allocation + 4 * r;
      achieved[r] = a[0] * f[0] + a[1] * f[1] + a[2] * f[2] + a[3] * f[3];
    }
    thrust_limited = abs(achieved[0] - wrench[0]) > 1e-9 * (1.0 + abs(wrench[0]));
    const V torque_scale = maximum(maximum(abs(wrench[1]), abs(wrench[2])), abs(wrench[3]));
    const V torque_error =
        maximum(maximum(abs(achieved[1] - wrench[1]), abs(achieved[2] - wrench[2])), abs(achieved[3] - wrench[3]));
    torque_limited = torque_error > 1e-9 * (1.0 + torque_scale);
  }
};

void run_sse2(MixerLanes& batch, const MixerModel& m, const Wrench* const* w, MixerOutput* const* out, int count) {
  batch.gather(w, count);
  batch.mix(m);
  batch.scatter(out, count);
}
__attribute__((target("avx2"))) void run_avx2(MixerLanes& batch, const MixerModel& m, const Wrench* const* w,
                                              MixerOutput* const* out, int count) {
  batch.gather_avx2(w, count);
  batch.mix(m);
  batch.scatter_avx2(out, count);
}

MixerModel& thread_model() {
  thread_local MixerModel model;
  return model;
}

}  // namespace

void mix_wrenches(const Quadcopter* const* quads, const Wrench* const* wrenches, MixerOutput* const* out,
                  std::size_t n, BatchLanes lanes) {
  if (lanes == BatchLanes::automatic) lanes = has_avx2() ? BatchLanes::avx2 : BatchLanes::sse2;
  MixerModel& model = thread_model();
  MixerLanes batch;
  for (std::size_t k = 0; k < n; k += 4) {
    const int count = static_cast<int>(n - k < 4 ? n - k : 4);
    if (!model.holds(quads + k, count)) model.gather(quads + k, count);
    if (lanes == BatchLanes::avx2)
      run_avx2(batch, model, wrenches + k, out + k, count);
    else
      run_sse2(batch, model, wrenches + k, out + k, count);
  }
}

}  // namespace ef::vehicle
