// Definitions of the realization-rows functors (only *_arch.cpp TUs include *_impl.hpp headers).
#pragma once
#include <immintrin.h>

#include <algorithm>
#include <type_traits>

#include "gustmc/kernels/cpu_dispatch.hpp"
#include "gustmc/kernels/realization_rows.hpp"

namespace gustmc::kernels {
namespace rows_detail {

/// [sample][ld] -> [realization][sample] for realizations [r0, r0 + rows) of `src` (rows <= 16),
/// row i going to dst[i][0 .. N). 4 x 4 SSE2 transposes: each source line (16 realizations, one
/// cache line) is read once and every destination row is written sequentially.
inline void copy_rows_portable(const float* src, std::int64_t ld, std::int64_t N, std::int64_t r0,
                               std::int64_t rows, float* const* dst) {
  std::int64_t n = 0;
#if defined(__SSE2__)
  const std::int64_t quads = rows / 4 * 4;
  if (quads > 0)
    for (; n + 4 <= N; n += 4) {
      const float* s0 = src + n * ld + r0;
      for (std::int64_t i = 0; i < quads; i += 4) {
        __m128 a0 = _mm_loadu_ps(s0 + i), a1 = _mm_loadu_ps(s0 + ld + i);
        __m128 a2 = _mm_loadu_ps(s0 + 2 * ld + i), a3 = _mm_loadu_ps(s0 + 3 * ld + i);
        _MM_TRANSPOSE4_PS(a0, a1, a2, a3);
        _mm_storeu_ps(dst[i] + n, a0);
        _mm_storeu_ps(dst[i + 1] + n, a1);
        _mm_storeu_ps(dst[i + 2] + n, a2);
        _mm_storeu_ps(dst[i + 3] + n, a3);
      }
      for (std::int64_t i = quads; i < rows; ++i)
        for (std::int64_t k = 0; k < 4; ++k) dst[i][n + k] = s0[k * ld + i];
    }
#endif
  for (; n < N; ++n)
    for (std::int64_t i = 0; i < rows; ++i) dst[i][n] = src[n * ld + r0 + i];
}

/// Portable sums: the realizations of a granule stay in L1 and the loop over r vectorizes.
inline void sums_portable(const float* x, std::int64_t ld, std::int64_t n_samples, std::int64_t r0,
                          std::int64_t r1, double* sum1, double* sum2) {
  std::fill(sum1 + r0, sum1 + r1, 0.0);
  std::fill(sum2 + r0, sum2 + r1, 0.0);
  for (std::int64_t n = 0; n < n_samples; ++n) {
    const float* row = x + n * ld;
    for (std::int64_t r = r0; r < r1; ++r) {
      const double v = row[r];
      sum1[r] += v;
      sum2[r] += v * v;
    }
  }
}

#if defined(__AVX512F__)
/// t[i] (row i, 16 lanes) -> t[j] (column j): the unpack / shuffle network of a 16 x 16 float
/// transpose. maskz forms: the plain ones pass an undefined vector that GCC 12 warns about.
inline void transpose16_in_registers(__m512 (&t)[16]) {
  const __mmask16 all = 0xFFFF;
  __m512 u[16];
    for (int i = 0; i < 8; ++i) {
      u[2 * i] = _mm512_maskz_unpacklo_ps(all, t[2 * i], t[2 * i + 1]);
      u[2 * i + 1] = _mm512_maskz_unpackhi_ps(all, t[2 * i], t[2 * i + 1]);
    }
    for (int i = 0; i < 4; ++i) {
      t[4 * i] = _mm512_maskz_shuffle_ps(all, u[4 * i], u[4 * i + 2], _MM_SHUFFLE(1, 0, 1, 0));
      t[4 * i + 1] = _mm512_maskz_shuffle_ps(all, u[4 * i], u[4 * i + 2], _MM_SHUFFLE(3, 2, 3, 2));
      t[4 * i + 2] = _mm512_maskz_shuffle_ps(all, u[4 * i + 1], u[4 * i + 3], _MM_SHUFFLE(1, 0, 1, 0));
      t[4 * i + 3] = _mm512_maskz_shuffle_ps(all, u[4 * i + 1], u[4 * i + 3], _MM_SHUFFLE(3, 2, 3, 2));
    }
    for (int i = 0; i < 4; ++i) {
      u[i] = _mm512_maskz_shuffle_f32x4(all, t[i], t[i + 4], 0x88);
      u[i + 4] = _mm512_maskz_shuffle_f32x4(all, t[i], t[i + 4], 0xdd);
      u[i + 8] = _mm512_maskz_shuffle_f32x4(all, t[i + 8], t[i + 12], 0x88);
      u[i + 12] = _mm512_maskz_shuffle_f32x4(all, t[i + 8], t[i + 12], 0xdd);
    }
    for (int i = 0; i < 4; ++i) {
      t[i] = _mm512_maskz_shuffle_f32x4(all, u[i], u[i + 8], 0x88);
      t[i + 8] = _mm512_maskz_shuffle_f32x4(all, u[i], u[i + 8], 0xdd);
      t[i + 4] = _mm512_maskz_shuffle_f32x4(all, u[i + 4], u[i + 12], 0x88);
      t[i + 12] = _mm512_maskz_shuffle_f32x4(all, u[i + 4], u[i + 12], 0xdd);
    }
}

/// 16 realizations per zmm pair, sums in registers, for `groups` groups from r0.
inline void sums_avx512(const float* x, std::int64_t ld, std::int64_t n_samples, std::int64_t r0,
                        std::int64_t groups, double* sum1, double* sum2) {
  for (std::int64_t gi = 0; gi < groups; ++gi) {
    const float* p = x + r0 + 16 * gi;
    __m512d a0 = _mm512_setzero_pd(), a1 = _mm512_setzero_pd();
    __m512d b0 = _mm512_setzero_pd(), b1 = _mm512_setzero_pd();
    for (std::int64_t n = 0; n < n_samples; ++n) {
      // Two 8-float loads and maskz conversions: the plain forms and the 512 -> 256 extraction
      // pass an undefined vector that GCC 12 warns about.
      const __m512d lo = _mm512_maskz_cvtps_pd(0xFF, _mm256_loadu_ps(p + n * ld));
      const __m512d hi = _mm512_maskz_cvtps_pd(0xFF, _mm256_loadu_ps(p + n * ld + 8));
      a0 = _mm512_add_pd(a0, lo);
      a1 = _mm512_add_pd(a1, hi);
      b0 = _mm512_add_pd(b0, _mm512_mul_pd(lo, lo));
      b1 = _mm512_add_pd(b1, _mm512_mul_pd(hi, hi));
    }
    double* s1 = sum1 + r0 + 16 * gi;
    double* s2 = sum2 + r0 + 16 * gi;
    _mm512_storeu_pd(s1, a0);
    _mm512_storeu_pd(s1 + 8, a1);
    _mm512_storeu_pd(s2, b0);
    _mm512_storeu_pd(s2 + 8, b1);
  }
}

inline void rows16_avx512(const float* src, std::int64_t ld, std::int64_t N, float* const* dst) {
  std::int64_t n = 0;
  for (; n + 16 <= N; n += 16) {
    __m512 t[16];
    for (int i = 0; i < 16; ++i) t[i] = _mm512_loadu_ps(src + (n + i) * ld);
    transpose16_in_registers(t);
    for (int j = 0; j < 16; ++j) _mm512_storeu_ps(dst[j] + n, t[j]);
  }
  for (; n < N; ++n)
    for (int j = 0; j < 16; ++j) dst[j][n] = src[n * ld + j];
}

/// The fused pass over 16 realizations: per 16 x 16 tile the sums and the transposed copy.
inline void sums_rows16_avx512(const float* x, std::int64_t ld, std::int64_t N, float* const* dst,
                               double* sum1, double* sum2) {
  __m512d a0 = _mm512_setzero_pd(), a1 = _mm512_setzero_pd();
  __m512d b0 = _mm512_setzero_pd(), b1 = _mm512_setzero_pd();
#define GUSTMC_ACCUMULATE16(p)                                           \
  do {                                                                    \
    const __m512d lo = _mm512_maskz_cvtps_pd(0xFF, _mm256_loadu_ps(p));     \
    const __m512d hi = _mm512_maskz_cvtps_pd(0xFF, _mm256_loadu_ps((p) + 8)); \
    a0 = _mm512_add_pd(a0, lo);                                           \
    a1 = _mm512_add_pd(a1, hi);                                           \
    b0 = _mm512_add_pd(b0, _mm512_mul_pd(lo, lo));                        \
    b1 = _mm512_add_pd(b1, _mm512_mul_pd(hi, hi));                        \
  } while (false)
  std::int64_t n = 0;
  for (; n + 16 <= N; n += 16) {
    __m512 t[16];
    for (int i = 0; i < 16; ++i) {
      t[i] = _mm512_loadu_ps(x + (n + i) * ld);
      GUSTMC_ACCUMULATE16(x + (n + i) * ld);  // the line just loaded: L1
    }
    transpose16_in_registers(t);
    for (int j = 0; j < 16; ++j) _mm512_storeu_ps(dst[j] + n, t[j]);
  }
  for (; n < N; ++n) {
    GUSTMC_ACCUMULATE16(x + n * ld);
    for (int j = 0; j < 16; ++j) dst[j][n] = x[n * ld + j];
  }
  _mm512_storeu_pd(sum1, a0);
  _mm512_storeu_pd(sum1 + 8, a1);
  _mm512_storeu_pd(sum2, b0);
  _mm512_storeu_pd(sum2 + 8, b1);
}
#undef GUSTMC_ACCUMULATE16
#endif

template <class Arch>
constexpr bool is_avx512 = std::is_same_v<Arch, arch_avx512>;

}  // namespace rows_detail

template <class Arch>
void RealizationSums::operator()(Arch, const float* x, std::int64_t ld, std::int64_t n_samples,
                                 std::int64_t r0, std::int64_t r1, double* sum1,
                                 double* sum2) const {
#if defined(__AVX512F__)
  if constexpr (rows_detail::is_avx512<Arch>) {
    const std::int64_t groups = (r1 - r0) / 16;
    rows_detail::sums_avx512(x, ld, n_samples, r0, groups, sum1, sum2);
    r0 += 16 * groups;
  }
#endif
  if (r0 < r1) rows_detail::sums_portable(x, ld, n_samples, r0, r1, sum1, sum2);
}

template <class Arch>
void RealizationSumsRows16::operator()(Arch, const float* x, std::int64_t ld, std::int64_t n_samples,
                                       float* const* dst, double* sum1, double* sum2) const {
#if defined(__AVX512F__)
  if constexpr (rows_detail::is_avx512<Arch>) {
    rows_detail::sums_rows16_avx512(x, ld, n_samples, dst, sum1, sum2);
    return;
  }
#endif
  rows_detail::sums_portable(x, ld, n_samples, 0, 16, sum1, sum2);
  rows_detail::copy_rows_portable(x, ld, n_samples, 0, 16, dst);
}

template <class Arch>
void RealizationRows::operator()(Arch, const float* x, std::int64_t ld, std::int64_t n_samples,
                                 std::int64_t r0, std::int64_t rows, float* const* dst) const {
#if defined(__AVX512F__)
  if constexpr (rows_detail::is_avx512<Arch>) {
    if (rows == 16) return rows_detail::rows16_avx512(x + r0, ld, n_samples, dst);
  }
#endif
  rows_detail::copy_rows_portable(x, ld, n_samples, r0, rows, dst);
}

}  // namespace gustmc::kernels
