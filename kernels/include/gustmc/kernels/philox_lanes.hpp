// Philox4x32-10 (Salmon et al. SC'11) over a lane type of 32-bit unsigned words: one counter per
// lane, the key shared by all lanes. With U = std::uint32_t it is the scalar (and CUDA per-thread)
// path; philox_lanes_simd.hpp specialises u32_lane for xsimd batches. Every lane's four output words
// equal Random123's r123::Philox4x32_R<10> for the same counter and key, bit for bit (known-answer
// test in tests/test_noise_philox.cpp), so random_stream.hpp stays the single definition of a stream.
#pragma once
#include <cstdint>
#include <cstring>

#include "gustmc/kernels/config.hpp"

namespace gustmc::kernels {

/// 32-bit word lane operations the Philox round needs. Specialised below for std::uint32_t.
template <class U>
struct u32_lane;

template <>
struct u32_lane<std::uint32_t> {
  using value = std::uint32_t;
  using float_lane = float;
  static constexpr int width = 1;
  GUSTMC_HD static GUSTMC_INLINE value broadcast(std::uint32_t x) { return x; }
  GUSTMC_HD static GUSTMC_INLINE value load(const std::uint32_t* p) { return *p; }
  GUSTMC_HD static GUSTMC_INLINE void store(std::uint32_t* p, value w) { *p = w; }
  /// hi, lo words of the 64-bit product a * m.
  GUSTMC_HD static GUSTMC_INLINE void mulhilo(value a, std::uint32_t m, value& hi, value& lo) {
    const std::uint64_t p = static_cast<std::uint64_t>(a) * m;
    hi = static_cast<std::uint32_t>(p >> 32);
    lo = static_cast<std::uint32_t>(p);
  }
  GUSTMC_HD static GUSTMC_INLINE value xor3(value a, value b, std::uint32_t k) { return a ^ b ^ k; }
  /// float(w) rounded to nearest (the exact conversion of the 32-bit unsigned word).
  GUSTMC_HD static GUSTMC_INLINE float to_float(value w) { return static_cast<float>(w); }
  /// The bits of a float and back (bit casts).
  GUSTMC_HD static GUSTMC_INLINE value bits(float f) {
    value w;
    memcpy(&w, &f, sizeof w);
    return w;
  }
  GUSTMC_HD static GUSTMC_INLINE float from_bits(value w) {
    float f;
    memcpy(&f, &w, sizeof f);
    return f;
  }
};

inline constexpr std::uint32_t philox_m0 = 0xD2511F53u;  // Random123 PHILOX_M4x32_0
inline constexpr std::uint32_t philox_m1 = 0xCD9E8D57u;  // PHILOX_M4x32_1
inline constexpr std::uint32_t philox_w0 = 0x9E3779B9u;  // PHILOX_W32_0 (golden ratio)
inline constexpr std::uint32_t philox_w1 = 0xBB67AE85u;  // PHILOX_W32_1 (sqrt(3) - 1)

/// Ten Philox4x32 rounds in place on the counters (c0, c1, c2, c3) with key (k0, k1); the key is
/// bumped between rounds (nine bumps), exactly as r123::Philox4x32_R<10>::operator().
template <class U>
GUSTMC_HD GUSTMC_INLINE void philox4x32_10(U& c0, U& c1, U& c2, U& c3, std::uint32_t k0,
                                           std::uint32_t k1) {
  using L = u32_lane<U>;
#if defined(__CUDA_ARCH__)
#pragma unroll
#endif
  for (int round = 0; round < 10; ++round) {
    U hi0, lo0, hi1, lo1;
    L::mulhilo(c0, philox_m0, hi0, lo0);
    L::mulhilo(c2, philox_m1, hi1, lo1);
    const U n0 = L::xor3(hi1, c1, k0);
    const U n2 = L::xor3(hi0, c3, k1);
    c0 = n0;
    c1 = lo1;
    c2 = n2;
    c3 = lo0;
    k0 += philox_w0;
    k1 += philox_w1;
  }
}

}  // namespace gustmc::kernels
