// Lane-type math for kernel bodies: lane<V> is specialised for the scalar lanes float and double here
// (host and device), and for xsimd::batch<T, Arch> in lane_math_simd.hpp (host only). A kernel body
// written against lane<V> serves the SIMD CPU path, the scalar reference and one CUDA thread per lane.
#pragma once
#include <cmath>
#include <cstdint>

#include "gustmc/kernels/config.hpp"

namespace gustmc::kernels {

template <class V>
struct lane;  // specialised below and in lane_math_simd.hpp

template <class T>
struct scalar_lane {
  using scalar = T;
  using value = T;
  static constexpr int width = 1;
  GUSTMC_HD static GUSTMC_INLINE T broadcast(T x) { return x; }
  GUSTMC_HD static GUSTMC_INLINE T load(const T* p) { return *p; }
  GUSTMC_HD static GUSTMC_INLINE T loadu(const T* p) { return *p; }
  GUSTMC_HD static GUSTMC_INLINE void store(T* p, T x) { *p = x; }
  GUSTMC_HD static GUSTMC_INLINE void storeu(T* p, T x) { *p = x; }
  /// a*b + c with one rounding (std::fma; CUDA fma/fmaf).
  GUSTMC_HD static GUSTMC_INLINE T fmadd(T a, T b, T c) { return std::fma(a, b, c); }
  /// c - a*b with one rounding.
  GUSTMC_HD static GUSTMC_INLINE T fnmadd(T a, T b, T c) { return std::fma(-a, b, c); }
  /// a*b - c with one rounding.
  GUSTMC_HD static GUSTMC_INLINE T fmsub(T a, T b, T c) { return std::fma(a, b, -c); }
  GUSTMC_HD static GUSTMC_INLINE T sqrt(T x) { return std::sqrt(x); }
  GUSTMC_HD static GUSTMC_INLINE T abs(T x) { return std::fabs(x); }
  GUSTMC_HD static GUSTMC_INLINE T min(T a, T b) { return a < b ? a : b; }
  GUSTMC_HD static GUSTMC_INLINE T max(T a, T b) { return a < b ? b : a; }
  GUSTMC_HD static GUSTMC_INLINE T sin(T x) { return std::sin(x); }
  GUSTMC_HD static GUSTMC_INLINE T cos(T x) { return std::cos(x); }
  GUSTMC_HD static GUSTMC_INLINE T log(T x) { return std::log(x); }
  /// Sine of |x| <= pi where the device has a faster approximation: __sinf on the GPU (float;
  /// |err| <= 2^-21.41 on [-pi, pi], CUDA C Programming Guide, intrinsic functions), std::sin on the
  /// host and for double.
  GUSTMC_HD static GUSTMC_INLINE T sin_fast(T x) {
#if defined(__CUDA_ARCH__)
    if constexpr (sizeof(T) == 4)
      return __sinf(x);
    else
      return std::sin(x);
#else
    return std::sin(x);
#endif
  }
  GUSTMC_HD static GUSTMC_INLINE T reduce_add(T x) { return x; }
};

template <>
struct lane<float> : scalar_lane<float> {};
template <>
struct lane<double> : scalar_lane<double> {};

}  // namespace gustmc::kernels
