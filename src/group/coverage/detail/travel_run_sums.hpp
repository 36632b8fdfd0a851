// The travel_time integrand over one run of a row (travel_run.cpp), in its two builds: AVX2 and SSE2.
// Declared here so that the tests can hold them against each other.
#pragma once

#include <cstddef>

namespace ef::coverage::detail {

// Per level m, over the n cells of a run (centres cx, weights w[m]), with d_k = sqrt((px[m] - cx_k)^2
// + e[m]) and r_k = 1 / max(d_k, floor): sum w, sum w d, sum w r and sum w r (px - cx). Four lanes,
// lane l taking cells 4j + l in order (the last group padded with weightless cells at x = 0, which
// add only zeros), combined as (0 + 1) + (2 + 3): both builds do the same operations on every lane
// and give the same bits.
struct RunSums {
  double w = 0.0, d = 0.0, r = 0.0, rx = 0.0;
};

void run_sums_sse2(const double* const* w, const double* cx, std::size_t n, const double* px, const double* e,
                   std::size_t levels, double floor, RunSums* out);
// Only where ef::has_avx2() (core/cpu_features.hpp).
void run_sums_avx2(const double* const* w, const double* cx, std::size_t n, const double* px, const double* e,
                   std::size_t levels, double floor, RunSums* out);

}  // namespace ef::coverage::detail
