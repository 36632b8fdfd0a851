// Event slots and target separation; see slots.hpp.
#include "group/dispatch/slots.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/grid_graph.hpp"
#include "group/coverage/coverage_problem.hpp"

namespace ef::dispatch {

double slot_radius(int uavs, double separation) {
  if (uavs <= 1) return 0.0;
  return separation / (2.0 * std::sin(std::numbers::pi / uavs));
}

std::vector<Vec3> event_slots(const Vec3& centre, int uavs, double separation, double rotation) {
  std::vector<Vec3> out;
  if (uavs <= 1) {
    out.push_back(centre);
    return out;
  }
  const double r = slot_radius(uavs, separation);
  for (int k = 0; k < uavs; ++k) {
    const double a = rotation + 2.0 * std::numbers::pi * k / uavs;
    Vec3 p = centre;
    p[0] += r * std::cos(a);
    p[1] += r * std::sin(a);
    out.push_back(p);
  }
  return out;
}

bool free_point(const Grid& grid, const Vec3& p) {
  if (!grid.contains(p)) return false;
  const auto c = grid.cell_of(p);
  return c && !grid.blocked(grid.index((*c)[0], (*c)[1], (*c)[2]));
}

std::vector<Vec3> event_slots(const Grid& grid, const Vec3& centre, int uavs, double separation) {
  if (uavs <= 1) {
    if (free_point(grid, centre)) return {centre};
    return {};
  }
  // In a 1-D domain the slots cannot form a circle; they line up along x instead.
  if (grid.dims() == 1) {
    std::vector<Vec3> out;
    for (int k = 0; k < uavs; ++k) {
      Vec3 p = centre;
      p[0] += separation * (k - 0.5 * (uavs - 1));
      if (!free_point(grid, p)) return {};
      out.push_back(p);
    }
    return out;
  }
  const double spacing = 2.0 * std::numbers::pi / uavs;
  for (double scale = 1.0; scale <= 4.0 + 1e-9; scale *= 1.1) {
    for (int turn = 0; turn < 36; ++turn) {
      auto slots = event_slots(centre, uavs, separation * scale, spacing * turn / 36.0);
      if (std::all_of(slots.begin(), slots.end(), [&](const Vec3& p) { return free_point(grid, p); })) return slots;
    }
  }
  return {};
}

double smallest_gap(const std::vector<Vec3>& targets, const std::vector<Vec3>& fixed) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < targets.size(); ++i) {
    for (std::size_t j = i + 1; j < targets.size(); ++j) best = std::min(best, (targets[i] - targets[j]).norm());
    for (const Vec3& f : fixed) best = std::min(best, (targets[i] - f).norm());
  }
  return best;
}

namespace {

// The centre of the free cell nearest to p (p itself when already free): the grid graph's rule.
Vec3 nearest_free(const Grid& grid, const Vec3& p) {
  if (free_point(grid, p)) return p;
  const std::size_t c = nearest_free_cell(grid, p);
  return c < grid.size() ? grid.centre(c) : p;
}

Vec3 split_direction(std::size_t i, std::size_t j, int dims) {
  // Golden-angle directions: distinct for distinct pairs, fixed by the indices alone.
  const double a = 2.399963229728653 * static_cast<double>(i * 7919 + j + 1);
  Vec3 d = Vec3::Zero();
  if (dims == 1) {
    d[0] = 1.0;
  } else {
    d[0] = std::cos(a);
    d[1] = std::sin(a);
  }
  return d;
}

}  // namespace

std::vector<Vec3> resolve_separation(std::vector<Vec3> targets, const std::vector<Vec3>& fixed, double separation,
                                     const Grid& grid, int rounds, const FreeSpace* space) {
  const int dims = grid.dims();
  const double goal = separation * (1.0 + 1e-6);
  auto settle = [&](Vec3& p) {
    p = nearest_free(grid, coverage::clamp_to_domain(grid, p));
    if (space) p = space->clamp(p);
  };
  for (auto& t : targets) settle(t);
  for (int round = 0; round < rounds; ++round) {
    bool moved = false;
    for (std::size_t i = 0; i < targets.size(); ++i) {
      for (std::size_t j = i + 1; j < targets.size(); ++j) {
        Vec3 d = targets[j] - targets[i];
        const double dist = d.norm();
        if (dist >= separation) continue;
        const Vec3 dir = dist > 1e-9 ? Vec3(d / dist) : split_direction(i, j, dims);
        const double push = 0.5 * (goal - dist);
        targets[i] -= push * dir;
        targets[j] += push * dir;
        settle(targets[i]);
        settle(targets[j]);
        moved = true;
      }
      for (std::size_t f = 0; f < fixed.size(); ++f) {
        Vec3 d = targets[i] - fixed[f];
        const double dist = d.norm();
        if (dist >= separation) continue;
        const Vec3 dir = dist > 1e-9 ? Vec3(d / dist) : split_direction(i, targets.size() + f, dims);
        targets[i] += (goal - dist) * dir;
        settle(targets[i]);
        moved = true;
      }
    }
    if (!moved) break;
  }
  return targets;
}

}  // namespace ef::dispatch
