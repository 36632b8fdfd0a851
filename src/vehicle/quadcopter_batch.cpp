// Quadcopter::step for four vehicles at once (see quadcopter_batch.hpp). The lane code below mirrors
// Quadcopter::derivative and Quadcopter::step operation by operation: the same products and sums in
// the same order (Eigen's included: its 4-term dot products and the allocation product as the scalar
// build evaluates them), and no fused multiply-add, so that each lane rounds as the scalar model does.
#include "vehicle/quadcopter_batch.hpp"

#include <cassert>
#include <cmath>
#include <cstdint>

#include "core/cpu_features.hpp"
#include "vehicle/lanes.hpp"

namespace ef::vehicle {

using lanes::V;

// The constants of four lanes' models, gathered once and kept while the lanes' models stay the same
// (model_id.hpp): a fleet of one airframe gathers them once.
struct LaneModel {
  std::uint32_t id[4] = {0, 0, 0, 0};
  bool filled = false;
  V drag[3], inertia[3], inverse_inertia[3], spin[4], allocation[16];
  V thrust_coefficient, inverse_mass, gravity, rotor_inertia, inverse_motor_time_constant, lo, hi;

  // Lane l models vehicle q[l] (the last vehicle fills the lanes beyond `count`).
  static const Quadcopter& lane(Quadcopter* const* q, int count, int l) { return *q[l < count ? l : count - 1]; }
  bool holds(Quadcopter* const* q, int count) const {
    if (!filled) return false;
    for (int l = 0; l < 4; ++l)
      if (lane(q, count, l).model_ != id[l]) return false;
    return true;
  }
  void gather(Quadcopter* const* q, int count) {
    for (int l = 0; l < 4; ++l) {
      const Quadcopter& quad = lane(q, count, l);
      const QuadcopterParams& p = quad.params_;
      id[l] = quad.model_;
      for (int i = 0; i < 3; ++i) {
        drag[i][l] = p.drag[i];
        inertia[i][l] = p.inertia[i];
        inverse_inertia[i][l] = quad.inverse_inertia_[i];
      }
      for (int i = 0; i < 4; ++i) spin[i][l] = quad.spin_[i];
      const Eigen::Matrix4d& a = quad.mixer_.allocation();
      for (int r = 0; r < 4; ++r)
        for (int i = 0; i < 4; ++i) allocation[4 * r + i][l] = a(r, i);
      assert((a.row(0).array() == 1.0).all() && "the lanes take row 0 of the allocation to be all ones");
      thrust_coefficient[l] = p.thrust_coefficient;
      inverse_mass[l] = quad.inverse_mass_;
      gravity[l] = p.gravity;
      rotor_inertia[l] = p.rotor_inertia;
      inverse_motor_time_constant[l] = quad.inverse_motor_time_constant_;
      lo[l] = p.min_rotor_speed;
      hi[l] = p.max_rotor_speed;
    }
    filled = true;
  }
};

struct QuadcopterLanes {
  static constexpr int S = StateIndex::size;
  V x[S];
  V command[4];
  V air[3];
  const LaneModel* model = nullptr;

  // Lane l <- vehicle q[l] (the last vehicle fills the lanes beyond `count`; their results are dropped).
  void gather(Quadcopter* const* q, const RotorVector* const* c, int count) {
    for (int l = 0; l < 4; ++l) {
      const int k = l < count ? l : count - 1;
      const Quadcopter& quad = *q[k];
      for (int i = 0; i < S; ++i) x[i][l] = quad.x_[i];
      for (int i = 0; i < 4; ++i) command[i][l] = (*c[k])[i];
      for (int i = 0; i < 3; ++i) air[i][l] = quad.air_[i];
    }
  }
  void scatter(Quadcopter* const* q, int count) const {
    for (int l = 0; l < count; ++l)
      for (int i = 0; i < S; ++i) q[l]->x_[i] = x[i][l];
  }
  // The same moves in 4 x 4 blocks of AVX2 registers (no lane written alone before a whole register is
  // read back).
  __attribute__((target("avx2"))) void gather_avx2(Quadcopter* const* q, const RotorVector* const* c, int count) {
    const double* row[4];
    const double* cmd[4];
    for (int l = 0; l < 4; ++l) {
      const int k = l < count ? l : count - 1;
      row[l] = q[k]->x_.data();
      cmd[l] = c[k]->data();
    }
    for (int i = 0; i + 4 <= S; i += 4) lanes::rows_to_lanes(row, i, x + i);
    lanes::rows_to_lanes(cmd, 0, command);
    for (int l = 0; l < 4; ++l) {
      const Quadcopter& quad = *q[l < count ? l : count - 1];
      x[S - 1][l] = quad.x_[S - 1];
      for (int i = 0; i < 3; ++i) air[i][l] = quad.air_[i];
    }
  }
  __attribute__((target("avx2"))) void scatter_avx2(Quadcopter* const* q, int count) const {
    double* row[4];
    for (int l = 0; l < count; ++l) row[l] = q[l]->x_.data();
    for (int i = 0; i + 4 <= S; i += 4) lanes::lanes_to_rows(x + i, row, i, count);
    for (int l = 0; l < count; ++l) q[l]->x_[S - 1] = x[S - 1][l];
  }

  // Quadcopter::derivative, lane by lane.
  __attribute__((always_inline)) inline void derivative(const V* s, const V* cmd, V* dx) const {
    const LaneModel& m = *model;
    const V qw = s[6], qx = s[7], qy = s[8], qz = s[9];
    const V inv_norm2 = 1.0 / (qw * qw + qx * qx + qy * qy + qz * qz);
    const V bz0 = 2.0 * (qx * qz + qw * qy) * inv_norm2;
    const V bz1 = 2.0 * (qy * qz - qw * qx) * inv_norm2;
    const V bz2 = 1.0 - 2.0 * (qx * qx + qy * qy) * inv_norm2;
    // Mixer::wrench_from_speeds: A (b omega^2)
    V t[4];
    for (int i = 0; i < 4; ++i) t[i] = m.thrust_coefficient * (s[13 + i] * s[13 + i]);
    // Row 0 of A is all ones (T = sum f_i, mixer.cpp), and 1.0 * t is t to the bit: its products are
    // left out.
    V u[4];
    u[0] = t[0] + t[1] + t[2] + t[3];
    for (int r = 1; r < 4; ++r) {
      const V* a = m.allocation + 4 * r;
      u[r] = a[0] * t[0] + a[1] * t[1] + a[2] * t[2] + a[3] * t[3];
    }
    for (int i = 0; i < 3; ++i) dx[i] = s[3 + i];
    dx[3] = (bz0 * u[0] - m.drag[0] * (s[3] - air[0])) * m.inverse_mass - 0.0;
    dx[4] = (bz1 * u[0] - m.drag[1] * (s[4] - air[1])) * m.inverse_mass - 0.0;
    dx[5] = (bz2 * u[0] - m.drag[2] * (s[5] - air[2])) * m.inverse_mass - m.gravity;
    const V p = s[10], q = s[11], r = s[12];
    dx[6] = 0.5 * (-qx * p - qy * q - qz * r);
    dx[7] = 0.5 * (qw * p + qy * r - qz * q);
    dx[8] = 0.5 * (qw * q + qz * p - qx * r);
    dx[9] = 0.5 * (qw * r + qx * q - qy * p);
    const V l0 = m.inertia[0] * p, l1 = m.inertia[1] * q, l2 = m.inertia[2] * r;
    // Eigen's 4-term dot in the scalar build: two 2-lane partial sums, (0 + 2) + (1 + 3).
    const V dot = (m.spin[0] * s[13] + m.spin[2] * s[15]) + (m.spin[1] * s[14] + m.spin[3] * s[16]);
    const V gyro = m.rotor_inertia * dot;
    const V c0 = q * l2 - r * l1, c1 = r * l0 - p * l2, c2 = p * l1 - q * l0;
    dx[10] = m.inverse_inertia[0] * (-c0 - gyro * q + u[1]);
    dx[11] = m.inverse_inertia[1] * (-c1 - gyro * -p + u[2]);
    // The scalar model's -gyro * 0.0 (the z part of Omega x e_z) is left out: it is a zero, so it changes
    // -c2 only where -c2 is itself a zero, and then only the zero's sign, which adding u[3] (never -0:
    // a sum of the thrusts b omega^2 >= +0 with both signs of the yaw ratio) removes.
    dx[12] = m.inverse_inertia[2] * (-c2 + u[3]);
    for (int i = 0; i < 4; ++i) dx[13 + i] = (cmd[i] - s[13 + i]) * m.inverse_motor_time_constant;
  }

  // Quadcopter::step, lane by lane (the motor lag is > 0 in every lane).
  __attribute__((always_inline)) inline void step(double dt) {
    const LaneModel& m = *model;
    V cmd[4];
    for (int i = 0; i < 4; ++i) {
      const V c = command[i] < m.lo ? m.lo : command[i];
      cmd[i] = c > m.hi ? m.hi : c;
    }
    V k1[S], k2[S], k3[S], k4[S], y[S];
    derivative(x, cmd, k1);
    for (int i = 0; i < S; ++i) y[i] = x[i] + 0.5 * dt * k1[i];
    derivative(y, cmd, k2);
    for (int i = 0; i < S; ++i) y[i] = x[i] + 0.5 * dt * k2[i];
    derivative(y, cmd, k3);
    for (int i = 0; i < S; ++i) y[i] = x[i] + dt * k3[i];
    derivative(y, cmd, k4);
    const double w = dt / 6.0;
    for (int i = 0; i < S; ++i) x[i] = x[i] + w * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    // segment<4>().normalize(): squared norm as Eigen sums it, then a division by its square root.
    V* qv = x + StateIndex::quaternion;
    const V z = (qv[0] * qv[0] + qv[2] * qv[2]) + (qv[1] * qv[1] + qv[3] * qv[3]);
    V root;
    for (int l = 0; l < 4; ++l) root[l] = z[l] > 0.0 ? std::sqrt(z[l]) : 1.0;
    for (int i = 0; i < 4; ++i) qv[i] = qv[i] / root;
  }
};

namespace {

void run_sse2(QuadcopterLanes& lanes, Quadcopter* const* q, const RotorVector* const* c, int count, double dt) {
  lanes.gather(q, c, count);
  lanes.step(dt);
  lanes.scatter(q, count);
}
__attribute__((target("avx2"))) void run_avx2(QuadcopterLanes& lanes, Quadcopter* const* q,
                                              const RotorVector* const* c, int count, double dt) {
  lanes.gather_avx2(q, c, count);
  lanes.step(dt);
  lanes.scatter_avx2(q, count);
}

bool lanes_model(const Quadcopter& q) {
  return q.params().motor_time_constant > 0.0 && (q.rotor_efficiency().array() == 1.0).all();
}

// This thread's lanes' constants, from the last group whose models differed from the group before.
LaneModel& thread_model() {
  thread_local LaneModel model;
  return model;
}

// Groups the vehicles the lanes model by four, and steps each group with `run`; the others by the
// scalar step.
template <typename Run>
void step_in_lanes(Quadcopter* const* quads, const RotorVector* const* commands, std::size_t n, double dt, Run run) {
  Quadcopter* group[4];
  const RotorVector* group_commands[4];
  int filled = 0;
  QuadcopterLanes lanes;
  LaneModel& model = thread_model();
  lanes.model = &model;
  auto flush = [&] {
    if (filled == 0) return;
    if (!model.holds(group, filled)) model.gather(group, filled);
    run(lanes, group, group_commands, filled, dt);
    filled = 0;
  };
  for (std::size_t k = 0; k < n; ++k) {
    if (!lanes_model(*quads[k])) {
      quads[k]->step(*commands[k], dt);
      continue;
    }
    group[filled] = quads[k];
    group_commands[filled] = commands[k];
    if (++filled == 4) flush();
  }
  flush();
}

}  // namespace

bool batch_lanes_available(BatchLanes lanes) {
  switch (lanes) {
    case BatchLanes::automatic:
    case BatchLanes::sse2:
      return true;
    case BatchLanes::avx2:
      return has_avx2();
  }
  return false;
}

void step_quadcopters(Quadcopter* const* quads, const RotorVector* const* commands, std::size_t n, double dt,
                      BatchLanes lanes) {
  if (lanes == BatchLanes::automatic) lanes = has_avx2() ? BatchLanes::avx2 : BatchLanes::sse2;
  if (lanes == BatchLanes::avx2)
    step_in_lanes(quads, commands, n, dt, run_avx2);
  else
    step_in_lanes(quads, commands, n, dt, run_sse2);
}

}  // namespace ef::vehicle
