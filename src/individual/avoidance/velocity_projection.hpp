// The barrier layer's per-vehicle problem (docs/avoidance.md, layer 2): the velocity nearest the wanted one
// that meets every neighbour's half-space, min |v - nominal|^2 subject to normal_k . v >= bound_k.
#pragma once

#include <cstddef>
#include <span>

#include "core/vec.hpp"

namespace ef::avoidance {

// Nearest neighbours a vehicle answers for; with the nearest walls (kMaxWalls), the most constraints one
// projection sees: two per neighbour (the pair's barrier and its vertical share, barrier.cpp) and one per wall.
inline constexpr std::size_t kMaxNeighbours = 16;
inline constexpr std::size_t kMaxWalls = 8;
inline constexpr std::size_t kMaxConstraints = 2 * kMaxNeighbours + kMaxWalls;

struct HalfSpace {
  Vec3 normal;   // unit
  double bound;  // normal . v >= bound
};

// Exact, by the incremental (Seidel) method; Hildreth's method where the constraints cannot all hold.
// At most kMaxConstraints constraints.
Vec3 project_velocity(const Vec3& nominal, std::span<const HalfSpace> constraints);

namespace detail {
// The same with the constraints as two arrays: exposed so that tests can check it against an independent
// solver.
Vec3 project_velocity(const Vec3& nominal, std::span<const Vec3> normals, std::span<const double> bounds);
}  // namespace detail

}  // namespace ef::avoidance
