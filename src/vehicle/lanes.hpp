// Four vehicles in the four lanes of a vector register, for the batched physics (quadcopter_batch.cpp)
// and mixers (mixer_batch.cpp): the lane type, and the 4 x 4 transposes that move four vehicles' rows of
// doubles into lanes and back in whole AVX2 registers (each lane's value is moved, never computed: the
// same bits).
#pragma once

#include <immintrin.h>

namespace ef::vehicle::lanes {

using V = double __attribute__((vector_size(32)));  // four lanes; SSE2 builds use register pairs

// out[j] lane l <- rows[l][first + j], j < 4.
__attribute__((target("avx2"), always_inline)) inline void rows_to_lanes(const double* const* rows, int first,
                                                                          V* out) {
  const __m256d a = _mm256_loadu_pd(rows[0] + first), b = _mm256_loadu_pd(rows[1] + first),
                c = _mm256_loadu_pd(rows[2] + first), d = _mm256_loadu_pd(rows[3] + first);
  const __m256d ab_even = _mm256_unpacklo_pd(a, b);  // a0 b0 a2 b2
  const __m256d ab_odd = _mm256_unpackhi_pd(a, b);   // a1 b1 a3 b3
  const __m256d cd_even = _mm256_unpacklo_pd(c, d);
  const __m256d cd_odd = _mm256_unpackhi_pd(c, d);
  _mm256_storeu_pd(reinterpret_cast<double*>(out + 0), _mm256_permute2f128_pd(ab_even, cd_even, 0x20));
  _mm256_storeu_pd(reinterpret_cast<double*>(out + 1), _mm256_permute2f128_pd(ab_odd, cd_odd, 0x20));
  _mm256_storeu_pd(reinterpret_cast<double*>(out + 2), _mm256_permute2f128_pd(ab_even, cd_even, 0x31));
  _mm256_storeu_pd(reinterpret_cast<double*>(out + 3), _mm256_permute2f128_pd(ab_odd, cd_odd, 0x31));
}

// rows[l][first + j] <- in[j] lane l, j < 4, for the first `count` rows.
__attribute__((target("avx2"), always_inline)) inline void lanes_to_rows(const V* in, double* const* rows, int first,
                                                                          int count) {
  const __m256d a = _mm256_loadu_pd(reinterpret_cast<const double*>(in + 0)),
                b = _mm256_loadu_pd(reinterpret_cast<const double*>(in + 1)),
                c = _mm256_loadu_pd(reinterpret_cast<const double*>(in + 2)),
                d = _mm256_loadu_pd(reinterpret_cast<const double*>(in + 3));
  const __m256d ab_even = _mm256_unpacklo_pd(a, b);
  const __m256d ab_odd = _mm256_unpackhi_pd(a, b);
  const __m256d cd_even = _mm256_unpacklo_pd(c, d);
  const __m256d cd_odd = _mm256_unpackhi_pd(c, d);
  const __m256d r[4] = {_mm256_permute2f128_pd(ab_even, cd_even, 0x20), _mm256_permute2f128_pd(ab_odd, cd_odd, 0x20),
                        _mm256_permute2f128_pd(ab_even, cd_even, 0x31), _mm256_permute2f128_pd(ab_odd, cd_odd, 0x31)};
  for (int l = 0; l < count; ++l) _mm256_storeu_pd(rows[l] + first, r[l]);
}

}  // namespace ef::vehicle::lanes
