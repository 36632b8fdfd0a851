// What is specific to the travel_time cost f_i = x / speed_i: its orders are not affine along a row,
// so a 2^N-ary tree with the same culling per node, every cell evaluated among its leaf's survivors.
#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <vector>

#include "group/coverage/detail/kernel_impl.hpp"

namespace ef::coverage {

void CoverageKernel::Impl::build_children(int idx) {
  std::array<std::array<std::array<int, 2>, 2>, 3> parts{};
  std::array<int, 3> count{1, 1, 1};
  const Node nd = nodes[static_cast<std::size_t>(idx)];
  bool leaf = true;
  for (std::size_t d = 0; d < 3; ++d) {
    const int extent = nd.b[d] - nd.a[d];
    if (extent > leaf_edge) {
      const int mid = nd.a[d] + extent / 2;
      parts[d][0] = {nd.a[d], mid};
      parts[d][1] = {mid, nd.b[d]};
      count[d] = 2;
      leaf = false;
    } else {
      parts[d][0] = {nd.a[d], nd.b[d]};
    }
  }
  if (leaf) {
    leaf_mass(idx);
    nodes[static_cast<std::size_t>(idx)].phi_offset = leaf_phi.size();
    const Grid& grid = problem.grid;
    for (int z = nd.a[2]; z < nd.b[2]; ++z)
      for (int y = nd.a[1]; y < nd.b[1]; ++y)
        for (int x = nd.a[0]; x < nd.b[0]; ++x)
          for (int m = 0; m < levels; ++m) leaf_phi.push_back(problem.density[static_cast<std::size_t>(m)][grid.index(x, y, z)]);
    return;
  }
  const int first = static_cast<int>(nodes.size());
  for (int z = 0; z < count[2]; ++z)
    for (int y = 0; y < count[1]; ++y)
      for (int x = 0; x < count[0]; ++x) {
        std::array<int, 3> a{parts[0][static_cast<std::size_t>(x)][0], parts[1][static_cast<std::size_t>(y)][0],
                             parts[2][static_cast<std::size_t>(z)][0]};
        std::array<int, 3> b{parts[0][static_cast<std::size_t>(x)][1], parts[1][static_cast<std::size_t>(y)][1],
                             parts[2][static_cast<std::size_t>(z)][1]};
        nodes.push_back(make_node(a, b));
      }
  const int children = count[0] * count[1] * count[2];
  nodes[static_cast<std::size_t>(idx)].first_child = first;
  nodes[static_cast<std::size_t>(idx)].child_count = children;
  for (int k = 0; k < children; ++k) build_children(first + k);
  double mass = 0.0;
  for (int k = 0; k < children; ++k) mass += nodes[static_cast<std::size_t>(first + k)].mass;
  nodes[static_cast<std::size_t>(idx)].mass = mass;
}

void CoverageKernel::Impl::collect_tasks(int idx) {
  const Node& nd = nodes[static_cast<std::size_t>(idx)];
  if (nd.cells <= kTaskCells || nd.first_child < 0) {
    tasks.push_back(idx);
    return;
  }
  for (int k = 0; k < nd.child_count; ++k) collect_tasks(nd.first_child + k);
}

// Top-K of `cands` by (f, index) at point q; returns how many were found (min(K, |cands|)).
int CoverageKernel::Impl::top_at(const std::vector<Vec3>& p, const std::vector<int>& cands, const double q[3], int K,
                                 double* tf, int* ti) const {
  int cnt = 0;
  for (int i : cands) {
    const Vec3& pi = p[static_cast<std::size_t>(i)];
    const double dx = q[0] - pi[0], dy = q[1] - pi[1], dz = q[2] - pi[2];
    const double f = f_of(static_cast<std::size_t>(i), dx * dx + dy * dy + dz * dz);
    if (cnt < K || f < tf[cnt - 1]) {
      int k = cnt < K ? cnt++ : cnt - 1;
      while (k > 0 && tf[k - 1] > f) {
        tf[k] = tf[k - 1];
        ti[k] = ti[k - 1];
        --k;
      }
      tf[k] = f;
      ti[k] = i;
    }
  }
  return cnt;
}

// travel_time: the tree with candidate culling, every cell evaluated among its node's survivors.
void CoverageKernel::Impl::visit(int idx, const std::vector<int>& parent, std::size_t depth,
                                 const std::vector<Vec3>& p, Scratch& s, ResponsibilityRegions* regions) const {
  const Node& nd = nodes[static_cast<std::size_t>(idx)];
  if (nd.mass == 0.0 && regions == nullptr) return;
  assert(depth < s.candidates.size());
  cull(nd.lo, nd.hi, parent, p, s, s.candidates[depth]);
  const int M = levels;
  if (nd.first_child >= 0) {
    // Children read this depth's list while writing their own: copy-free since depth differs.
    for (int k = 0; k < nd.child_count; ++k) visit(nd.first_child + k, s.candidates[depth], depth + 1, p, s, regions);
    return;
  }
  // Leaf: cell by cell among the survivors.
  const Grid& grid = problem.grid;
  s.top_f.resize(static_cast<std::size_t>(M));
  s.top_i.resize(static_cast<std::size_t>(M));
  const bool squared = problem.cost == CostKind::squared;
  const double* phi = leaf_phi.data() + nd.phi_offset;  // M per cell, in this loop's order
  for (int z = nd.a[2]; z < nd.b[2]; ++z)
    for (int y = nd.a[1]; y < nd.b[1]; ++y)
      for (int x = nd.a[0]; x < nd.b[0]; ++x, phi += M) {
        const std::size_t cell = grid.index(x, y, z);
        if (grid.blocked(cell)) {
          if (regions)
            for (int m = 0; m < M; ++m) regions->owner[static_cast<std::size_t>(m)][cell] = -1;
          continue;
        }
        const double q[3] = {centre[0][static_cast<std::size_t>(x)], centre[1][static_cast<std::size_t>(y)],
                             centre[2][static_cast<std::size_t>(z)]};
        if (regions == nullptr) {
          bool any = false;
          for (int m = 0; m < M && !any; ++m) any = phi[m] != 0.0;
          if (!any) continue;
        }
        top_at(p, s.candidates[depth], q, M, s.top_f.data(), s.top_i.data());
        for (int m = 0; m < M; ++m) {
          const int i = s.top_i[static_cast<std::size_t>(m)];
          if (regions) regions->owner[static_cast<std::size_t>(m)][cell] = i;
          const double w = phi[m];
          if (w == 0.0) continue;
          const Vec3& pi = p[static_cast<std::size_t>(i)];
          const double f = s.top_f[static_cast<std::size_t>(m)];
          s.cost.add(w * f);
          const double ex = pi[0] - q[0], ey = pi[1] - q[1], ez = pi[2] - q[2];
          if (squared) {
            // eq. (5): 2 phi (p_i - q)
            accumulate(s, i, 2.0 * w * ex, 2.0 * w * ey, 2.0 * w * ez, 2.0 * w, w);
          } else {
            // ERRATA note 7 with f_i(x) = x / v_i: f_i' = 1 / v_i, times the unit vector (p_i - q)/|p_i - q|.
            const double v = problem.speed(static_cast<std::size_t>(i));
            const double d = f * v;
            const double g = d > 0.0 ? w / (v * d) : 0.0;
            accumulate(s, i, g * ex, g * ey, g * ez, w / (v * std::max(d, half_cell)), w);
          }
        }
      }
}

}  // namespace ef::coverage
