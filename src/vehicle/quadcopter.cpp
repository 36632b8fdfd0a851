// Rigid-body model of paper III-A, integrated by RK4 with a renormalised attitude quaternion.
#include "vehicle/quadcopter.hpp"

#include <cassert>
#include <cmath>

namespace ef::vehicle {

namespace {

Eigen::Quaterniond quaternion_of(const QuadcopterStateVector& x) {
  const auto q = x.segment<4>(StateIndex::quaternion);
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
}

void store_quaternion(QuadcopterStateVector& x, const Eigen::Quaterniond& q) {
  x.segment<4>(StateIndex::quaternion) << q.w(), q.x(), q.y(), q.z();
}

}  // namespace

Quadcopter::Quadcopter(const QuadcopterParams& params) : params_(params), mixer_(params) {
  params_.validate();
  model_ = model_id(params_);
  inverse_inertia_ = params_.inertia.cwiseInverse();
  inverse_mass_ = 1.0 / params_.mass;
  inverse_motor_time_constant_ = params_.motor_time_constant > 0.0 ? 1.0 / params_.motor_time_constant : 0.0;
  const RotorGeometry g = rotor_geometry(params_.layout, params_.arm_length);
  spin_ << g.spin[0], g.spin[1], g.spin[2], g.spin[3];
  reset_hover(Vec3::Zero());
}

void Quadcopter::reset(const Vec3& position, const Eigen::Matrix3d& attitude, const RotorVector& rotor_speed) {
  x_.setZero();
  x_.segment<3>(StateIndex::position) = position;
  store_quaternion(x_, Eigen::Quaterniond(attitude).normalized());
  x_.segment<4>(StateIndex::rotor_speed) = rotor_speed;
}

void Quadcopter::reset_hover(const Vec3& position, double yaw) {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  reset(position, r, RotorVector::Constant(params_.hover_rotor_speed()));
}

void Quadcopter::set_velocity(const Vec3& velocity) { x_.segment<3>(StateIndex::velocity) = velocity; }
void Quadcopter::set_body_rates(const Vec3& body_rates) { x_.segment<3>(StateIndex::body_rates) = body_rates; }

void Quadcopter::set_state_vector(const QuadcopterStateVector& x) {
  assert(x.allFinite());
  x_ = x;
  store_quaternion(x_, quaternion_of(x_).normalized());
}

Eigen::Quaterniond Quadcopter::quaternion() const { return quaternion_of(x_); }

RotorVector Quadcopter::clamp_command(const RotorVector& rotor_speed_command) const {
  return rotor_speed_command.cwiseMax(params_.min_rotor_speed).cwiseMin(params_.max_rotor_speed);
}

void Quadcopter::set_rotor_efficiency(const RotorVector& efficiency) {
  efficiency_ = efficiency.cwiseMax(0.0).cwiseMin(1.0);
  rotor_fault_ = (efficiency_.array() != 1.0).any();
}

Wrench Quadcopter::wrench_of(const RotorVector& rotor_speed) const {
  if (!rotor_fault_) return mixer_.wrench_from_speeds(rotor_speed);
  const RotorVector thrusts = (params_.thrust_coefficient * rotor_speed.array().square()).matrix();
  return mixer_.wrench_from_thrusts(thrusts.cwiseProduct(efficiency_));
}

QuadcopterStateVector Quadcopter::derivative(const QuadcopterStateVector& x, const RotorVector& command) const {
  QuadcopterStateVector dx;
  const Vec3 v = x.segment<3>(StateIndex::velocity);
  const Vec3 omega_body = x.segment<3>(StateIndex::body_rates);
  const RotorVector rotor = x.segment<4>(StateIndex::rotor_speed);
  const double qw = x[StateIndex::quaternion], qx = x[StateIndex::quaternion + 1],
               qy = x[StateIndex::quaternion + 2], qz = x[StateIndex::quaternion + 3];
  // RK4 stages see a slightly non-unit quaternion; R is that of the normalised one. Only R e_z, the
  // body z axis in the inertial frame, enters the translational equation.
  const double inv_norm2 = 1.0 / (qw * qw + qx * qx + qy * qy + qz * qz);
  const Vec3 body_z(2.0 * (qx * qz + qw * qy) * inv_norm2, 2.0 * (qy * qz - qw * qx) * inv_norm2,
                    1.0 - 2.0 * (qx * qx + qy * qy) * inv_norm2);

  const Wrench u = wrench_of(rotor);
  const double thrust = u[0];
  const Vec3 torque = u.tail<3>();

  dx.segment<3>(StateIndex::position) = v;
  // m xi'' = -m g e_z + R e_z T - C (xi' - v_air)
  dx.segment<3>(StateIndex::velocity) =
      (body_z * thrust - params_.drag.cwiseProduct(v - air_)) * inverse_mass_ - Vec3(0, 0, params_.gravity);
  // q' = 1/2 q (x) (0, Omega)
  const double p = omega_body.x(), q = omega_body.y(), r = omega_body.z();
  dx[StateIndex::quaternion] = 0.5 * (-qx * p - qy * q - qz * r);
  dx[StateIndex::quaternion + 1] = 0.5 * (qw * p + qy * r - qz * q);
  dx[StateIndex::quaternion + 2] = 0.5 * (qw * q + qz * p - qx * r);
  dx[StateIndex::quaternion + 3] = 0.5 * (qw * r + qx * q - qy * p);
  // I Omega' = -Omega x I Omega - G + tau,  G = I_r (Omega x e_z) sum (-1)^(i+1) omega_i
  const Vec3 angular_momentum = params_.inertia.cwiseProduct(omega_body);
  const Vec3 gyroscopic = params_.rotor_inertia * spin_.dot(rotor) * Vec3(q, -p, 0.0);  // Omega x e_z
  dx.segment<3>(StateIndex::body_rates) =
      inverse_inertia_.cwiseProduct(-omega_body.cross(angular_momentum) - gyroscopic + torque);
  // Motor lag. With no lag the rotors take the command at once (handled in step()).
  if (params_.motor_time_constant > 0.0) {
    dx.segment<4>(StateIndex::rotor_speed) = (command - rotor) * inverse_motor_time_constant_;
  } else {
    dx.segment<4>(StateIndex::rotor_speed).setZero();
  }
  return dx;
}

void Quadcopter::step(const RotorVector& rotor_speed_command, double dt) {
  assert(dt > 0.0 && std::isfinite(dt));
  const RotorVector command = clamp_command(rotor_speed_command);
  if (params_.motor_time_constant <= 0.0) x_.segment<4>(StateIndex::rotor_speed) = command;
  // Classical RK4 on the whole state.
  const QuadcopterStateVector k1 = derivative(x_, command);
  const QuadcopterStateVector k2 = derivative(x_ + 0.5 * dt * k1, command);
  const QuadcopterStateVector k3 = derivative(x_ + 0.5 * dt * k2, command);
  const QuadcopterStateVector k4 = derivative(x_ + dt * k3, command);
  x_ += (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  x_.segment<4>(StateIndex::quaternion).normalize();
  assert(x_.allFinite() && "quadcopter state must stay finite");
}

VehicleState Quadcopter::vehicle_state(double time) const {
  VehicleState s;
  s.time = time;
  s.position = position();
  s.velocity = velocity();
  s.attitude = attitude();
  s.body_rates = body_rates();
  return s;
}

}  // namespace ef::vehicle
