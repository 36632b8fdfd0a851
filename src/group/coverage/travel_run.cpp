// travel_time in the row sweep: a run of cells whose ordered top M is fixed, integrated cell by cell
// (the square root admits no prefix sums). Per level one pass over the run's cells with the owner's
// position fixed: f = d / v, and ERRATA note 7's gradient terms phi (p - c) / (v d) and Weiszfeld
// step scale phi / (v max(d, cell / 2)).
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "group/coverage/detail/kernel_impl.hpp"

namespace ef::coverage {

namespace {

// Over the n cells of a run, with d_k = sqrt((px - cx_k)^2 + e) and r_k = 1 / max(d_k, floor):
// sum w, sum w d, sum w r and sum w r (px - cx). Four lanes, each summed in cell order and combined
// as (0 + 1) + (2 + 3): the same bits whatever vector width the compiler gives the lanes.
struct RunSums {
  double w = 0.0, d = 0.0, r = 0.0, rx = 0.0;
};

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
RunSums run_sums(const double* w, const double* cx, std::size_t n, double px, double e, double floor) {
  double sw[4] = {0, 0, 0, 0}, sd[4] = {0, 0, 0, 0}, sr[4] = {0, 0, 0, 0}, srx[4] = {0, 0, 0, 0};
  std::size_t k = 0;
  for (; k + 4 <= n; k += 4)
    for (std::size_t l = 0; l < 4; ++l) {
      const double dx = px - cx[k + l];
      const double d = std::sqrt(dx * dx + e);
      const double wr = w[k + l] / std::max(d, floor);
      sw[l] += w[k + l];
      sd[l] += w[k + l] * d;
      sr[l] += wr;
      srx[l] += wr * dx;
    }
  for (std::size_t l = 0; k < n; ++k, ++l) {
    const double dx = px - cx[k];
    const double d = std::sqrt(dx * dx + e);
    const double wr = w[k] / std::max(d, floor);
    sw[l] += w[k];
    sd[l] += w[k] * d;
    sr[l] += wr;
    srx[l] += wr * dx;
  }
  RunSums out;
  out.w = (sw[0] + sw[1]) + (sw[2] + sw[3]);
  out.d = (sd[0] + sd[1]) + (sd[2] + sd[3]);
  out.r = (sr[0] + sr[1]) + (sr[2] + sr[3]);
  out.rx = (srx[0] + srx[1]) + (srx[2] + srx[3]);
  return out;
}

}  // namespace

void CoverageKernel::Impl::integrate_travel_run(const Scratch::RowPlan& plan, std::size_t run, int x, int end,
                                                Scratch& s, const std::vector<Vec3>& p) const {
  const auto uM = static_cast<std::size_t>(levels);
  const auto offset = static_cast<std::size_t>(x - plan.x0);
  const auto n = static_cast<std::size_t>(end - x);
  const double* cx = centre[0].data() + x;
  double cost = 0.0;
  for (std::size_t m = 0; m < uM; ++m) {
    const int i = plan.owner[run * uM + m];
    const double* w = problem.density[m].data() + plan.row + offset;
    const Vec3& pi = p[static_cast<std::size_t>(i)];
    const double e = plan.e[run * uM + m];
    RunSums sum = run_sums(w, cx, n, pi[0], e, half_cell);
    if (sum.w == 0.0) continue;
    // The gradient's 1 / d differs from the step scale's 1 / max(d, cell / 2) only on cells within half
    // a cell of the UAV (none unless the row passes that close): those cells again, exactly.
    double g = sum.r, gx = sum.rx;
    if (e < half_cell * half_cell)
      for (std::size_t k = 0; k < n; ++k) {
        const double dx = pi[0] - cx[k];
        const double d = std::sqrt(dx * dx + e);
        if (d >= half_cell) continue;
        const double exact = d > 0.0 ? w[k] / d : 0.0, floored = w[k] / half_cell;
        g += exact - floored;
        gx += (exact - floored) * dx;
      }
    const double v = problem.speed(static_cast<std::size_t>(i));
    cost += sum.d / v;
    accumulate(s, i, gx / v, g * (pi[1] - plan.qy) / v, g * (pi[2] - plan.qz) / v, sum.r / v, sum.w);
  }
  s.cost.add(cost);
}

}  // namespace ef::coverage
