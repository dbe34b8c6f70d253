// Lane operations the sum-of-sinusoids bodies need beyond lane<V>: unsigned phase lanes (a phase is
// an unsigned integer in turns, 2^bits = one turn), quadrant selection.
// This header specialises sos_lane<V> for the scalar lanes float and double (host and device);
// sos_lane_simd.hpp specialises it for xsimd batches (host only).
//
// Phase width: float lanes keep the top 32 bits of the 64-bit phase (2^-32 turn = 1.5e-9 rad, far
// below fp32 resolution), double lanes all 64 bits. The 64-bit phase itself is what is exact: the
// 32-bit view is taken from it, never accumulated on its own.
#pragma once
#include <cstdint>
#include <type_traits>

#include "gustmc/kernels/config.hpp"
#include "gustmc/kernels/lane_math.hpp"

#if defined(__CUDA_ARCH__)
#define GUSTMC_SOS_UNROLL _Pragma("unroll")
#elif defined(__CUDACC__)
#define GUSTMC_SOS_UNROLL  // nvcc's host pass: the host compiler would warn on "unroll"
#elif defined(__GNUC__) && !defined(__clang__)
#define GUSTMC_SOS_UNROLL _Pragma("GCC unroll 32")
#elif defined(__clang__)
#define GUSTMC_SOS_UNROLL _Pragma("unroll")
#else
#define GUSTMC_SOS_UNROLL
#endif

namespace gustmc::kernels {

template <class V>
struct sos_lane;

/// Scalar lanes: a phase is the full 64-bit word; float lanes view its top 32 bits.
template <class T>
struct sos_scalar_lane {
  using real = T;
  static constexpr int width = 1;
  static constexpr int turn_bits = sizeof(T) == 4 ? 32 : 64;
  using uscalar = std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>;
  using iscalar = std::conditional_t<sizeof(T) == 4, std::int32_t, std::int64_t>;
  using uvec = uscalar;
  using phase = std::uint64_t;  // running 64-bit phase of one lane

  GUSTMC_HD static GUSTMC_INLINE uvec ubroadcast(uscalar x) { return x; }
  GUSTMC_HD static GUSTMC_INLINE phase phase_load(const std::uint64_t* p) { return *p; }
  GUSTMC_HD static GUSTMC_INLINE void phase_add(phase& p, const phase& d) { p += d; }
  GUSTMC_HD static GUSTMC_INLINE uvec phase_top(const phase& p) {
    return static_cast<uscalar>(p >> (64 - turn_bits));
  }
  /// The unsigned word read as two's complement, converted to T.
  GUSTMC_HD static GUSTMC_INLINE T to_real_signed(uvec x) {
    return static_cast<T>(static_cast<iscalar>(x));
  }
  /// (q & 1) ? odd : even
  GUSTMC_HD static GUSTMC_INLINE T select_odd(uvec q, T odd, T even) { return (q & 1u) ? odd : even; }
  /// (q & 2) ? -x : x
  GUSTMC_HD static GUSTMC_INLINE T negate_if_bit1(uvec q, T x) { return (q & 2u) ? -x : x; }
  /// v ^ (v >> (bits-1)) with an arithmetic shift: the reflection that folds a phase onto a half turn.
  GUSTMC_HD static GUSTMC_INLINE uvec sign_fold(uvec v) {
    return v ^ static_cast<uscalar>(static_cast<iscalar>(v) >> (turn_bits - 1));
  }
};

template <>
struct sos_lane<float> : sos_scalar_lane<float> {};
template <>
struct sos_lane<double> : sos_scalar_lane<double> {};

}  // namespace gustmc::kernels
