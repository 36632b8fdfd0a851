// Quadcopter::step for four vehicles at once (see quadcopter_batch.hpp). The lane code below mirrors
// Quadcopter::derivative and Quadcopter::step operation by operation: the same products and sums in
// the same order (Eigen's included: its 4-term dot products and the allocation product as the scalar
// build evaluates them), and no fused multiply-add, so that each lane rounds as the scalar model does.
#include "vehicle/quadcopter_batch.hpp"

#include <cmath>

#include "core/cpu_features.hpp"

namespace ef::vehicle {

namespace {

using V = double __attribute__((vector_size(32)));  // four lanes; SSE2 builds use register pairs

}  // namespace

struct QuadcopterLanes {
  static constexpr int S = StateIndex::size;
  V x[S];
  V command[4];
  V drag[3], air[3], inertia[3], inverse_inertia[3], spin[4], allocation[16];
  V thrust_coefficient, inverse_mass, gravity, rotor_inertia, inverse_motor_time_constant, lo, hi;

  // Lane l <- vehicle q[l] (the last vehicle fills the lanes beyond `count`; their results are dropped).
  void gather(Quadcopter* const* q, const RotorVector* const* c, int count) {
    for (int l = 0; l < 4; ++l) {
      const int k = l < count ? l : count - 1;
      const Quadcopter& quad = *q[k];
      const QuadcopterParams& p = quad.params_;
      for (int i = 0; i < S; ++i) x[i][l] = quad.x_[i];
      for (int i = 0; i < 4; ++i) command[i][l] = (*c[k])[i];
      for (int i = 0; i < 3; ++i) {
        drag[i][l] = p.drag[i];
        air[i][l] = quad.air_[i];
        inertia[i][l] = p.inertia[i];
        inverse_inertia[i][l] = quad.inverse_inertia_[i];
      }
      for (int i = 0; i < 4; ++i) spin[i][l] = quad.spin_[i];
      const Eigen::Matrix4d& a = quad.mixer_.allocation();
      for (int r = 0; r < 4; ++r)
        for (int i = 0; i < 4; ++i) allocation[4 * r + i][l] = a(r, i);
      thrust_coefficient[l] = p.thrust_coefficient;
      inverse_mass[l] = quad.inverse_mass_;
      gravity[l] = p.gravity;
      rotor_inertia[l] = p.rotor_inertia;
      inverse_motor_time_constant[l] = quad.inverse_motor_time_constant_;
      lo[l] = p.min_rotor_speed;
      hi[l] = p.max_rotor_speed;
    }
  }
  void scatter(Quadcopter* const* q, int count) const {
    for (int l = 0; l < count; ++l)
      for (int i = 0; i < S; ++i) q[l]->x_[i] = x[i][l];
  }

  // Quadcopter::derivative, lane by lane.
  __attribute__((always_inline)) inline void derivative(const V* s, const V* cmd, V* dx) const {
    const V qw = s[6], qx = s[7], qy = s[8], qz = s[9];
    const V inv_norm2 = 1.0 / (qw * qw + qx * qx + qy * qy + qz * qz);
    const V bz0 = 2.0 * (qx * qz + qw * qy) * inv_norm2;
    const V bz1 = 2.0 * (qy * qz - qw * qx) * inv_norm2;
    const V bz2 = 1.0 - 2.0 * (qx * qx + qy * qy) * inv_norm2;
    // Mixer::wrench_from_speeds: A (b omega^2)
    V t[4];
    for (int i = 0; i < 4; ++i) t[i] = thrust_coefficient * (s[13 + i] * s[13 + i]);
    V u[4];
    for (int r = 0; r < 4; ++r) {
      const V* a = allocation + 4 * r;
      u[r] = a[0] * t[0] + a[1] * t[1] + a[2] * t[2] + a[3] * t[3];
    }
    for (int i = 0; i < 3; ++i) dx[i] = s[3 + i];
    dx[3] = (bz0 * u[0] - drag[0] * (s[3] - air[0])) * inverse_mass - 0.0;
    dx[4] = (bz1 * u[0] - drag[1] * (s[4] - air[1])) * inverse_mass - 0.0;
    dx[5] = (bz2 * u[0] - drag[2] * (s[5] - air[2])) * inverse_mass - gravity;
    const V p = s[10], q = s[11], r = s[12];
    dx[6] = 0.5 * (-qx * p - qy * q - qz * r);
    dx[7] = 0.5 * (qw * p + qy * r - qz * q);
    dx[8] = 0.5 * (qw * q + qz * p - qx * r);
    dx[9] = 0.5 * (qw * r + qx * q - qy * p);
    const V l0 = inertia[0] * p, l1 = inertia[1] * q, l2 = inertia[2] * r;
    // Eigen's 4-term dot in the scalar build: two 2-lane partial sums, (0 + 2) + (1 + 3).
    const V dot = (spin[0] * s[13] + spin[2] * s[15]) + (spin[1] * s[14] + spin[3] * s[16]);
    const V gyro = rotor_inertia * dot;
    const V c0 = q * l2 - r * l1, c1 = r * l0 - p * l2, c2 = p * l1 - q * l0;
    dx[10] = inverse_inertia[0] * (-c0 - gyro * q + u[1]);
    dx[11] = inverse_inertia[1] * (-c1 - gyro * -p + u[2]);
    dx[12] = inverse_inertia[2] * (-c2 - gyro * 0.0 + u[3]);
    for (int i = 0; i < 4; ++i) dx[13 + i] = (cmd[i] - s[13 + i]) * inverse_motor_time_constant;
  }

  // Quadcopter::step, lane by lane (the motor lag is > 0 in every lane).
  __attribute__((always_inline)) inline void step(double dt) {
    V cmd[4];
    for (int i = 0; i < 4; ++i) {
      const V c = command[i] < lo ? lo : command[i];
      cmd[i] = c > hi ? hi : c;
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

void run_sse2(QuadcopterLanes& lanes, double dt) { lanes.step(dt); }
__attribute__((target("avx2"))) void run_avx2(QuadcopterLanes& lanes, double dt) { lanes.step(dt); }

bool lanes_model(const Quadcopter& q) {
  return q.params().motor_time_constant > 0.0 && (q.rotor_efficiency().array() == 1.0).all();
}

// Groups the vehicles the lanes model by four, and steps each group with `run`; the others by the
// scalar step.
template <typename Run>
void step_in_lanes(Quadcopter* const* quads, const RotorVector* const* commands, std::size_t n, double dt, Run run) {
  Quadcopter* group[4];
  const RotorVector* group_commands[4];
  int filled = 0;
  QuadcopterLanes lanes;
  auto flush = [&] {
    if (filled == 0) return;
    lanes.gather(group, group_commands, filled);
    run(lanes, dt);
    lanes.scatter(group, filled);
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
    step_in_lanes(quads, commands, n, dt, [](QuadcopterLanes& l, double h) { run_avx2(l, h); });
  else
    step_in_lanes(quads, commands, n, dt, [](QuadcopterLanes& l, double h) { run_sse2(l, h); });
}

}  // namespace ef::vehicle
