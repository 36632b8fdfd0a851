// The interned models (model_id.hpp): a list of every parameter set seen, compared bit for bit.
#include "vehicle/model_id.hpp"

#include <bit>
#include <cstdint>
#include <deque>
#include <mutex>

namespace ef::vehicle {

namespace {

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

bool same_bits(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y()) && same_bits(a.z(), b.z());
}

bool same_model(const QuadcopterParams& a, const QuadcopterParams& b) {
  return a.name == b.name && same_bits(a.mass, b.mass) && same_bits(a.inertia, b.inertia) &&
         same_bits(a.arm_length, b.arm_length) && same_bits(a.thrust_coefficient, b.thrust_coefficient) &&
         same_bits(a.yaw_torque_ratio, b.yaw_torque_ratio) && same_bits(a.rotor_inertia, b.rotor_inertia) &&
         same_bits(a.min_rotor_speed, b.min_rotor_speed) && same_bits(a.max_rotor_speed, b.max_rotor_speed) &&
         same_bits(a.motor_time_constant, b.motor_time_constant) && same_bits(a.drag, b.drag) &&
         same_bits(a.gravity, b.gravity) && a.layout == b.layout;
}

}  // namespace

std::uint32_t model_id(const QuadcopterParams& params) {
  static std::mutex mutex;
  static std::deque<QuadcopterParams> models;
  const std::lock_guard<std::mutex> lock(mutex);
  for (std::size_t k = 0; k < models.size(); ++k)
    if (same_model(models[k], params)) return static_cast<std::uint32_t>(k);
  models.push_back(params);
  return static_cast<std::uint32_t>(models.size() - 1);
}

}  // namespace ef::vehicle
