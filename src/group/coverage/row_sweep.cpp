// The row sweep (see docs/coverage.md): along each row the runs of cells where the ordered top M is
// constant. Squared cost: each run integrated in O(M) from per-row prefix records of phi; travel_time:
// cell by cell in one vectorised pass per run and level (travel_run.cpp).
#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <cmath>
#include <limits>
#include <vector>

#include "group/coverage/detail/kernel_impl.hpp"

namespace ef::coverage {

void CoverageKernel::Impl::build_rows() {
  const Grid& grid = problem.grid;
  const auto uM = static_cast<std::size_t>(levels);
  const bool squared = problem.cost == CostKind::squared;
  if (squared) {
    // 2M + 1 doubles, padded to a power of two up to a cache line (8), to whole lines beyond.
    stride = 2 * uM + 1;
    stride = stride <= 8 ? std::bit_ceil(stride) : (stride + 7) / 8 * 8;
    prefix.assign(grid.size() * stride, 0.0);
    prefix.shrink_to_fit();
  }
  std::size_t slot = 0;
  std::vector<Neumaier> s0(uM), s1(uM);
  for (int t : tasks) {
    const Node& tile = nodes[static_cast<std::size_t>(t)];
    task_slot.push_back(slot);
    task_row.push_back(row_has_mass.size());
    for (int z = tile.a[2]; z < tile.b[2]; ++z)
      for (int y = tile.a[1]; y < tile.b[1]; ++y) {
        const std::size_t row = grid.index(tile.a[0], y, z);
        // Compensated running sums: each stored prefix is within an ulp or so of the exact sum.
        std::fill(s0.begin(), s0.end(), Neumaier{});
        std::fill(s1.begin(), s1.end(), Neumaier{});
        Neumaier s2;
        for (int x = tile.a[0]; x < tile.b[0]; ++x) {
          const std::size_t cell = row + static_cast<std::size_t>(x - tile.a[0]);
          if (!squared) {
            for (std::size_t m = 0; m < uM; ++m) s0[m].add(problem.density[m][cell]);
            continue;
          }
          const double u = centre[0][static_cast<std::size_t>(x)] - tile.o[0];
          double* out = prefix.data() + (slot + static_cast<std::size_t>(x - tile.a[0])) * stride;
          for (std::size_t m = 0; m < uM; ++m) {
            const double w = problem.density[m][cell];
            s0[m].add(w);
            s1[m].add(w * u);
            s2.add(w * u * u);
            out[2 * m] = s0[m].value();
            out[2 * m + 1] = s1[m].value();
          }
          out[2 * uM] = s2.value();
        }
        bool mass = false;
        for (const auto& level : s0) mass = mass || level.value() != 0.0;
        row_has_mass.push_back(mass ? 1 : 0);
        slot += static_cast<std::size_t>(tile.b[0] - tile.a[0]);
      }
  }
  assert(slot == grid.size());
}

// One tile: its candidates culled once, then its rows with mass (all rows when
// the regions are wanted), each planned and integrated one row later; the last is flushed here.
void CoverageKernel::Impl::sweep_tile(int task, const std::vector<Vec3>& p, const std::vector<int>& all, Scratch& s,
                                      ResponsibilityRegions* regions) const {
  const Node& tile = nodes[static_cast<std::size_t>(tasks[static_cast<std::size_t>(task)])];
  if (tile.mass != 0.0 || regions != nullptr) {
    cull(tile.lo, tile.hi, all, p, s, s.candidates[0]);
    const auto t = static_cast<std::size_t>(task);
    const std::size_t width = static_cast<std::size_t>(tile.b[0] - tile.a[0]);
    std::size_t r = 0;
    for (int z = tile.a[2]; z < tile.b[2]; ++z)
      for (int y = tile.a[1]; y < tile.b[1]; ++y, ++r)
        if (regions != nullptr || row_has_mass[task_row[t] + r])
          sweep_row(tile, y, z, task_slot[t] + r * width, s.candidates[0], p, s, regions);
    flush_row(s, p, regions);
  }
}

// One row of a tile: cells x in [tile.a[0], tile.b[0]) at fixed (y, z). The UAVs are ordered by
// f_i, equally by t_i = s_i |c - p_i|^2 (s_i = 1 for squared, 1 / speed_i^2 for travel_time: f_i^2).
// Along the row t_a(x) - t_b(x) = D + B (x - x_q) + A (x - x_q)^2 with A = s_a - s_b: affine for
// squared and for equal speeds, so from a cell q whose ordered top M (T_1 .. T_M, by (f, index)) is
// known, that order holds on every cell up to the first x where an adjacent pair T_k, T_k+1 or an
// outsider j against T_M changes sign; with unequal speeds the difference is a quadratic (the
// boundary an Apollonius circle), crossed at most twice, and the bound is its first root past q.
// Squared cost: such a run of cells is integrated in O(M) from the row prefix sums: sum phi |c - p|^2 =
// S2 - 2 u_p S1 + (u_p^2 + e) S0 (u_p = x_p - o_x, e = the (y, z) part of |c - p|^2), and eq. (5)
// 2 sum phi (p - c) = 2 (S0 u_p - S1, S0 (y_p - y), S0 (z_p - z)); travel_time: cell by cell
// (travel_run.cpp). A run stops a margin before each crossing, so cells near a crossing start a run
// of their own and are decided there exactly, as the cell-by-cell definition decides them (ties by
// index). Cost per row: O(C (1 + E)), C the row's candidates, E the changes of the ordered top M.
// `slot`: the row's first slot in `prefix`. The row is planned here (its runs and their owners) and
// integrated by flush_row when the next row has been planned, so that the prefix records of its runs,
// prefetched now, are in cache by then.
void CoverageKernel::Impl::sweep_row(const Node& tile, int y, int z, std::size_t slot,
                                     const std::vector<int>& tile_cands, const std::vector<Vec3>& p, Scratch& s,
                                     ResponsibilityRegions* regions) const {
  const Grid& grid = problem.grid;
  const int M = levels;
  const auto uM = static_cast<std::size_t>(M);
  const bool squared = problem.cost == CostKind::squared;
  const int x0 = tile.a[0], x1 = tile.b[0];
  const std::size_t row = grid.index(x0, y, z);
  const double* P = squared ? prefix.data() + slot * stride : nullptr;  // P + (x - x0) * stride: the prefix at cell x
  const double qy = centre[1][static_cast<std::size_t>(y)], qz = centre[2][static_cast<std::size_t>(z)];
  // Row culling, cull() on the row's segment: f_min = f of the x-distance to [lo_x, hi_x] and e,
  // f_max = f of the distance to the farther end; keep f_min <= the M-th smallest f_max.
  const std::size_t T = tile_cands.size();
  s.fmin.resize(T);
  s.order_tmp.resize(T);
  s.top_f.resize(uM);
  double* fmin = s.fmin.data();
  double* ek = s.order_tmp.data();
  double* kth = s.top_f.data();  // the M smallest f_max, ascending
  std::size_t filled = 0;
  for (std::size_t k = 0; k < T; ++k) {
    const auto i = static_cast<std::size_t>(tile_cands[k]);
    const Vec3& pk = p[i];
    const double dy = qy - pk[1], dz = qz - pk[2];
    const double e = dy * dy + dz * dz;
    const double below = tile.lo[0] - pk[0], above = pk[0] - tile.hi[0];
    const double outside = std::max({below, above, 0.0});
    const double far = std::max(std::fabs(below), std::fabs(above));
    ek[k] = e;
    fmin[k] = f_of(i, outside * outside + e);
    const double fmax = f_of(i, far * far + e);
    if (filled < uM || fmax < kth[filled - 1]) {
      std::size_t j = filled < uM ? filled++ : filled - 1;
      while (j > 0 && kth[j - 1] > fmax) {
        kth[j] = kth[j - 1];
        --j;
      }
      kth[j] = fmax;
    }
  }
  const double r = kth[uM - 1];
  const double cut = T <= uM ? std::numeric_limits<double>::infinity() : r + kTieMargin * std::fabs(r);
  s.row_cands.clear();
  s.row_px.clear();
  s.row_e.clear();
  s.row_s.clear();
  bool equal_s = true;
  for (std::size_t k = 0; k < T; ++k)
    if (fmin[k] <= cut) {
      const auto i = static_cast<std::size_t>(tile_cands[k]);
      s.row_cands.push_back(tile_cands[k]);
      s.row_px.push_back(p[i][0]);
      s.row_e.push_back(ek[k]);
      const double v = problem.speed(i);
      s.row_s.push_back(squared ? 1.0 : 1.0 / (v * v));
      equal_s = equal_s && s.row_s.back() == s.row_s.front();
    }
  const std::size_t C = s.row_cands.size();
  s.row_f.resize(C);
  s.row_t.resize(C);
  s.row_top.resize(uM);
  const double width = tile.hi[0] - tile.lo[0];
  const double grid_lo_x = grid.lo()[0], cell_x = grid.cell_size(0);
  const double ox = tile.o[0];
  const double* px = s.row_px.data();
  const double* e = s.row_e.data();
  const double* sk = s.row_s.data();
  double* f = s.row_f.data();
  // The order key of the bounds: f itself for squared, t = s |c - p|^2 (= f^2) for travel_time.
  double* t = squared ? f : s.row_t.data();
  int* top = s.row_top.data();
  const int plan_index = s.pending == 0 ? 1 : 0;
  Scratch::RowPlan& plan = s.plans[static_cast<std::size_t>(plan_index)];
  plan.clear();
  plan.P = P;
  plan.row = row;
  plan.x0 = x0;
  plan.qy = qy;
  plan.qz = qz;
  int x = x0;
  while (x < x1) {
    const double qx = centre[0][static_cast<std::size_t>(x)];
    // The top M at cell x by key (ties by index: candidates are in index order).
    auto rank = [&](const double* key) {
      int cnt = 0;
      for (std::size_t k = 0; k < C; ++k) {
        const double fk = key[k];
        if (cnt < M || fk < key[top[cnt - 1]]) {
          int j = cnt < M ? cnt++ : cnt - 1;
          while (j > 0 && key[top[j - 1]] > fk) {
            top[j] = top[j - 1];
            --j;
          }
          top[j] = static_cast<int>(k);
        }
      }
      assert(cnt == M);
    };
    // The order at cell x by t. For squared t = f, the cell-by-cell definition itself; for travel_time
    // the order by f wherever no two keys that matter lie within tol (checked below).
    for (std::size_t k = 0; k < C; ++k) {
      const double dx = qx - px[k];
      t[k] = sk[k] * (dx * dx + e[k]);
    }
    rank(t);
    // The run: every pair that must keep its order stays apart by more than a rounding margin.
    // Along the run every t that decides a crossing stays below 2 (t_M + s_M width^2) (t_M = t of the
    // M-th at qx), so its rounding is far below tol. Branch-free where the differences are affine:
    // the tests are masks.
    const auto last_top = static_cast<std::size_t>(top[uM - 1]);
    const double t_last = t[last_top], px_last = px[last_top], e_last = e[last_top], s_last = sk[last_top];
    const double tol = kRunMargin * (t_last + s_last * width * width);
    constexpr double inf = std::numeric_limits<double>::infinity();
    double limit = inf;
    auto bound = [&](double ta, double pxa, double ea, double sa, double tb, double pxb, double eb, double sb) {
      // a before b at qx
      const double D = ta - tb;
      if (!(D < -tol)) return qx;  // near a tie: this cell on its own
      const double A = sa - sb;
      if (A == 0.0) {
        const double slope = 2.0 * sa * (pxb - pxa);  // dD/dx
        const bool same = pxa == pxb && ea == eb;     // the same point: the same t everywhere
        return same || !(slope > 0.0) ? inf : qx + (-tol - D) / slope;
      }
      // D(u) + tol = A u^2 + B u + c, u = x - qx, c < 0: its first positive root, in the stable form.
      const double B = 2.0 * (sa * (qx - pxa) - sb * (qx - pxb));
      const double c = D + tol;
      const double disc = B * B - 4.0 * A * c;
      if (!(disc >= 0.0)) return inf;  // never crosses (A < 0 then)
      const double root = std::sqrt(disc);
      if (B > 0.0) return qx - 2.0 * c / (B + root);
      return A > 0.0 ? qx + (root - B) / (2.0 * A) : inf;  // A < 0 and B <= 0: falls away from the tie
    };
    auto linear = [&](double ta, double pxa, double ea, double tb, double pxb, double eb) {  // equal s
      const double D = ta - tb;
      const double slope = 2.0 * s_last * (pxb - pxa);
      const double cross = slope > 0.0 ? qx + (-tol - D) / slope : inf;
      const bool same = pxa == pxb && ea == eb;
      return same ? inf : (D < -tol ? cross : qx);
    };
    for (std::size_t m = 0; m + 1 < uM; ++m) {
      const auto a = static_cast<std::size_t>(top[m]), b = static_cast<std::size_t>(top[m + 1]);
      limit = std::min(limit, equal_s ? linear(t[a], px[a], e[a], t[b], px[b], e[b])
                                      : bound(t[a], px[a], e[a], sk[a], t[b], px[b], e[b], sk[b]));
    }
    // Outsiders against the M-th: the top's own entries get t = inf, which bounds nothing.
    for (std::size_t m = 0; m < uM; ++m) t[top[m]] = inf;
    if (equal_s) {
      // Four partial minima: the divisions overlap instead of queueing behind one chain of min.
      std::array<double, 4> part{inf, inf, inf, inf};
      std::size_t k = 0;
      for (; k + 4 <= C; k += 4)
        for (std::size_t l = 0; l < 4; ++l)
          part[l] = std::min(part[l], linear(t_last, px_last, e_last, t[k + l], px[k + l], e[k + l]));
      for (; k < C; ++k) part[0] = std::min(part[0], linear(t_last, px_last, e_last, t[k], px[k], e[k]));
      limit = std::min({limit, part[0], part[1], part[2], part[3]});
    } else {
      for (std::size_t k = 0; k < C; ++k)
        if (t[k] != inf) limit = std::min(limit, bound(t_last, px_last, e_last, s_last, t[k], px[k], e[k], sk[k]));
    }
    if (!squared && !(limit > qx)) {
      // A near tie at this cell, which is a run of its own: its order by f, exactly as the definition.
      for (std::size_t k = 0; k < C; ++k) {
        const double dx = qx - px[k];
        f[k] = f_of(static_cast<std::size_t>(s.row_cands[k]), dx * dx + e[k]);
      }
      rank(f);
    }
    // The run is the cells from x whose centres lie before `limit`: centre_j = lo + (j + 1/2) h.
    int end = x1;
    const double guess = (limit - grid_lo_x) / cell_x - 0.5;
    if (guess < static_cast<double>(x1)) end = std::max(x + 1, static_cast<int>(std::ceil(guess)));
    while (end > x + 1 && !(centre[0][static_cast<std::size_t>(end - 1)] < limit)) --end;
    while (end < x1 && centre[0][static_cast<std::size_t>(end)] < limit) ++end;
    if (squared) {
      // The prefix record at the run's last cell is read when this row is integrated, a row from now:
      // fetch it now (the prefix array is far larger than the caches).
      const double* hiP = P + static_cast<std::size_t>(end - 1 - x0) * stride;
      __builtin_prefetch(hiP);
      if (stride > 8) __builtin_prefetch(hiP + stride - 1);
    }
    plan.end.push_back(end);
    for (std::size_t m = 0; m < uM; ++m) {
      const auto k = static_cast<std::size_t>(top[m]);
      plan.owner.push_back(s.row_cands[k]);
      plan.up.push_back(px[k] - ox);
      plan.e.push_back(e[k]);
    }
    x = end;
  }
  flush_row(s, p, regions);
  s.pending = plan_index;
}

// The owners of run r, cells [x, end) of the plan's row, into the regions (-1 on blocked cells).
void CoverageKernel::Impl::write_owners(const Scratch::RowPlan& plan, std::size_t r, int x, int end,
                                        ResponsibilityRegions* regions) const {
  const Grid& grid = problem.grid;
  const auto uM = static_cast<std::size_t>(levels);
  for (std::size_t m = 0; m < uM; ++m) {
    const int i = plan.owner[r * uM + m];
    auto& owner = regions->owner[m];
    for (int c = x; c < end; ++c) {
      const std::size_t cell = plan.row + static_cast<std::size_t>(c - plan.x0);
      owner[cell] = grid.blocked(cell) ? -1 : i;
    }
  }
}

// Integrates the pending row plan, if any: each run [start, end) per level from the prefix sums,
// sum phi |c - p|^2 = S2 - 2 u_p S1 + (u_p^2 + e) S0 and eq. (5) 2 sum phi (p - c) =
// 2 (S0 u_p - S1, S0 (y_p - y), S0 (z_p - z)).
void CoverageKernel::Impl::flush_row(Scratch& s, const std::vector<Vec3>& p, ResponsibilityRegions* regions) const {
  if (s.pending < 0) return;
  const Scratch::RowPlan& plan = s.plans[static_cast<std::size_t>(s.pending)];
  s.pending = -1;
  const auto uM = static_cast<std::size_t>(levels);
  const double* loP = nullptr;  // the prefix before the run (at its previous cell)
  int x = plan.x0;
  for (std::size_t r = 0; r < plan.end.size(); ++r) {
    const int end = plan.end[r];
    if (problem.cost != CostKind::squared) {
      integrate_travel_run(plan, r, x, end, s, p);
      if (regions) write_owners(plan, r, x, end, regions);
      x = end;
      continue;
    }
    const double* hiP = plan.P + static_cast<std::size_t>(end - 1 - plan.x0) * stride;
    const auto run = [&](std::size_t k) { return hiP[k] - (loP ? loP[k] : 0.0); };
    double cost = run(2 * uM);  // sum phi u^2 over the run and every level
    for (std::size_t m = 0; m < uM; ++m) {
      const std::size_t at = r * uM + m;
      const int i = plan.owner[at];
      const double S0 = run(2 * m);
      if (S0 != 0.0) {
        const double S1 = run(2 * m + 1);
        const Vec3& pi = p[static_cast<std::size_t>(i)];
        const double up = plan.up[at];
        cost += (up * up + plan.e[at]) * S0 - 2.0 * up * S1;
        accumulate(s, i, 2.0 * (S0 * up - S1), 2.0 * S0 * (pi[1] - plan.qy), 2.0 * S0 * (pi[2] - plan.qz), 2.0 * S0, S0);
      }
    }
    if (regions) write_owners(plan, r, x, end, regions);
    s.cost.add(cost);
    loP = hiP;
    x = end;
  }
}

}  // namespace ef::coverage
