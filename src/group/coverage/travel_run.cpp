// travel_time in the row sweep: a run of cells whose ordered top M is fixed, integrated cell by cell
// (the square root admits no prefix sums). Per level one pass over the run's cells with the owner's
// position fixed: f = d / v, and ERRATA note 7's gradient terms phi (p - c) / (v d) and Weiszfeld
// step scale phi / (v max(d, cell / 2)).
#include <algorithm>
#include <cmath>
#include <cstddef>

#include <immintrin.h>

#include "core/cpu_features.hpp"
#include "group/coverage/detail/kernel_impl.hpp"
#include "group/coverage/detail/travel_run_sums.hpp"

namespace ef::coverage {

namespace detail {

namespace {

RunSums combine(const double* w, const double* d, const double* r, const double* rx) {
  RunSums out;
  out.w = (w[0] + w[1]) + (w[2] + w[3]);
  out.d = (d[0] + d[1]) + (d[2] + d[3]);
  out.r = (r[0] + r[1]) + (r[2] + r[3]);
  out.rx = (rx[0] + rx[1]) + (rx[2] + rx[3]);
  return out;
}

}  // namespace

void run_sums_sse2(const double* const* w, const double* cx, std::size_t n, const double* px, const double* e,
                   std::size_t levels, double floor, RunSums* out) {
  const __m128d F = _mm_set1_pd(floor);
  const std::size_t full = n / 4 * 4, rem = n - full;
  // The padded last group, half by half: cells full, full + 1 | full + 2, full + 3.
  auto part = [&](const double* a, int h) {
    const double* q = a + full + 2 * static_cast<std::size_t>(h);
    const std::size_t have = rem > 2 * static_cast<std::size_t>(h) ? rem - 2 * static_cast<std::size_t>(h) : 0;
    return have >= 2 ? _mm_loadu_pd(q) : (have == 1 ? _mm_load_sd(q) : _mm_setzero_pd());
  };
  const __m128d cx_tail[2] = {part(cx, 0), part(cx, 1)};
  for (std::size_t m = 0; m < levels; ++m) {
    const __m128d P = _mm_set1_pd(px[m]), E = _mm_set1_pd(e[m]);
    __m128d sw[2], sd[2], sr[2], srx[2];
    for (int h = 0; h < 2; ++h) sw[h] = sd[h] = sr[h] = srx[h] = _mm_setzero_pd();
    auto step = [&](int h, __m128d W, __m128d C) {
      const __m128d dx = _mm_sub_pd(P, C);
      const __m128d d = _mm_sqrt_pd(_mm_add_pd(_mm_mul_pd(dx, dx), E));
      const __m128d wr = _mm_div_pd(W, _mm_max_pd(d, F));
      sw[h] = _mm_add_pd(sw[h], W);
      sd[h] = _mm_add_pd(sd[h], _mm_mul_pd(W, d));
      sr[h] = _mm_add_pd(sr[h], wr);
      srx[h] = _mm_add_pd(srx[h], _mm_mul_pd(wr, dx));
    };
    const double* wm = w[m];
    for (std::size_t k = 0; k < full; k += 4)
      for (int h = 0; h < 2; ++h) step(h, _mm_loadu_pd(wm + k + 2 * h), _mm_loadu_pd(cx + k + 2 * h));
    if (rem != 0)
      for (int h = 0; h < 2; ++h) step(h, part(wm, h), cx_tail[h]);
    alignas(16) double l[4][4];
    for (int h = 0; h < 2; ++h) {
      _mm_store_pd(l[0] + 2 * h, sw[h]);
      _mm_store_pd(l[1] + 2 * h, sd[h]);
      _mm_store_pd(l[2] + 2 * h, sr[h]);
      _mm_store_pd(l[3] + 2 * h, srx[h]);
    }
    out[m] = combine(l[0], l[1], l[2], l[3]);
  }
}

__attribute__((target("avx2"))) void run_sums_avx2(const double* const* w, const double* cx, std::size_t n,
                                                   const double* px, const double* e, std::size_t levels,
                                                   double floor, RunSums* out) {
  const __m256d F = _mm256_set1_pd(floor);
  const std::size_t full = n / 4 * 4, rem = n - full;
  const __m256i mask = _mm256_cmpgt_epi64(_mm256_set1_epi64x(static_cast<long long>(rem)), _mm256_setr_epi64x(0, 1, 2, 3));
  const __m256d cx_tail = _mm256_maskload_pd(cx + full, mask);
  for (std::size_t m = 0; m < levels; ++m) {
    const __m256d P = _mm256_set1_pd(px[m]), E = _mm256_set1_pd(e[m]);
    __m256d sw = _mm256_setzero_pd(), sd = sw, sr = sw, srx = sw;
    const double* wm = w[m];
    for (std::size_t k = 0; k < n; k += 4) {
      const bool whole = k < full;
      const __m256d W = whole ? _mm256_loadu_pd(wm + k) : _mm256_maskload_pd(wm + full, mask);
      const __m256d dx = _mm256_sub_pd(P, whole ? _mm256_loadu_pd(cx + k) : cx_tail);
      const __m256d d = _mm256_sqrt_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), E));
      const __m256d wr = _mm256_div_pd(W, _mm256_max_pd(d, F));
      sw = _mm256_add_pd(sw, W);
      sd = _mm256_add_pd(sd, _mm256_mul_pd(W, d));
      sr = _mm256_add_pd(sr, wr);
      srx = _mm256_add_pd(srx, _mm256_mul_pd(wr, dx));
    }
    alignas(32) double l[4][4];
    _mm256_store_pd(l[0], sw);
    _mm256_store_pd(l[1], sd);
    _mm256_store_pd(l[2], sr);
    _mm256_store_pd(l[3], srx);
    out[m] = combine(l[0], l[1], l[2], l[3]);
  }
}

}  // namespace detail

namespace {

using RunSumsFn = void (*)(const double* const*, const double*, std::size_t, const double*, const double*,
                           std::size_t, double, detail::RunSums*);
const RunSumsFn run_sums = has_avx2() ? detail::run_sums_avx2 : detail::run_sums_sse2;

}  // namespace

void CoverageKernel::Impl::integrate_travel_run(const Scratch::RowPlan& plan, std::size_t run, int x, int end,
                                                Scratch& s, const std::vector<Vec3>& p) const {
  constexpr std::size_t kChunk = 8;  // levels per call
  const auto uM = static_cast<std::size_t>(levels);
  const auto offset = static_cast<std::size_t>(x - plan.x0);
  const auto n = static_cast<std::size_t>(end - x);
  const double* cx = centre[0].data() + x;
  double cost = 0.0;
  for (std::size_t m0 = 0; m0 < uM; m0 += kChunk) {
    const std::size_t count = std::min(kChunk, uM - m0);
    const double* w[kChunk];
    double px[kChunk];
    detail::RunSums sums[kChunk];
    for (std::size_t j = 0; j < count; ++j) {
      w[j] = problem.density[m0 + j].data() + plan.row + offset;
      px[j] = p[static_cast<std::size_t>(plan.owner[run * uM + m0 + j])][0];
    }
    const double* e = plan.e.data() + run * uM + m0;
    run_sums(w, cx, n, px, e, count, half_cell, sums);
    for (std::size_t j = 0; j < count; ++j) {
      const detail::RunSums& sum = sums[j];
      if (sum.w == 0.0) continue;
      const int i = plan.owner[run * uM + m0 + j];
      const Vec3& pi = p[static_cast<std::size_t>(i)];
      // The gradient's 1 / d differs from the step scale's 1 / max(d, cell / 2) only on cells within
      // half a cell of the UAV (none unless the row passes that close): those cells again, exactly.
      double g = sum.r, gx = sum.rx;
      if (e[j] < half_cell * half_cell)
        for (std::size_t k = 0; k < n; ++k) {
          const double dx = pi[0] - cx[k];
          const double d = std::sqrt(dx * dx + e[j]);
          if (d >= half_cell) continue;
          const double exact = d > 0.0 ? w[j][k] / d : 0.0, floored = w[j][k] / half_cell;
          g += exact - floored;
          gx += (exact - floored) * dx;
        }
      const double iv = 1.0 / problem.speed(static_cast<std::size_t>(i));
      cost += sum.d * iv;
      accumulate(s, i, gx * iv, g * (pi[1] - plan.qy) * iv, g * (pi[2] - plan.qz) * iv, sum.r * iv, sum.w);
    }
  }
  s.cost.add(cost);
}

}  // namespace ef::coverage
