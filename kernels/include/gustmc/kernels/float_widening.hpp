// float <-> double conversions of D::size lanes for the double-precision CPU kernels (the
// statistics' sums, the loads response): exact widening, narrowing rounded to nearest as
// static_cast<float> does. Host only (kernels/src/*_arch.cpp TUs).
#pragma once
#include <immintrin.h>

#include <type_traits>
#include <xsimd/xsimd.hpp>

namespace gustmc::kernels {

/// D::size floats at p widened to doubles (exact).
template <class Arch>
inline xsimd::batch<double, Arch> load_widened(const float* p) {
  if constexpr (std::is_base_of_v<xsimd::avx512f, Arch>)
    return _mm512_maskz_cvtps_pd(0xFF, _mm256_loadu_ps(p));  // maskz: no GCC 12 -Wmaybe-uninitialized
  else if constexpr (std::is_base_of_v<xsimd::avx, Arch>)
    return _mm256_cvtps_pd(_mm_loadu_ps(p));
  else
    return _mm_cvtps_pd(_mm_castpd_ps(_mm_load_sd(reinterpret_cast<const double*>(p))));
}

/// D::size doubles rounded to floats (round to nearest even, as static_cast<float>) stored at p.
template <class Arch>
inline void store_narrowed(float* p, const xsimd::batch<double, Arch>& v) {
  if constexpr (std::is_base_of_v<xsimd::avx512f, Arch>)
    _mm256_storeu_ps(p, _mm512_maskz_cvtpd_ps(0xFF, v));  // maskz: no GCC 12 -Wmaybe-uninitialized
  else if constexpr (std::is_base_of_v<xsimd::avx, Arch>)
    _mm_storeu_ps(p, _mm256_cvtpd_ps(v));
  else
    _mm_store_sd(reinterpret_cast<double*>(p), _mm_castps_pd(_mm_cvtpd_ps(v)));
}

}  // namespace gustmc::kernels
