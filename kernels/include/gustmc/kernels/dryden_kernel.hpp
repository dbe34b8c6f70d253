// The Dryden kernel: white noise -> discrete linear forming filter -> store, for a batch of
// realizations that are the SIMD lanes, the recursion running along x (Beal 1993, Dryden section).
// One channel is a discrete state-space system built by the engine (engine/src/forming_filter.cpp):
//
//   x_0 = init z                  (stationary start, z ~ N(0, I) from StreamPurpose::initial_state)
//   y_s = out[0] . x_s            (u, v, w or p)      y1_s = out[1] . x_s   (q or r by filter)
//   x_{s+1} = phi x_s + gamma e_s (e_s: `noises` normals of StreamPurpose::white_noise per step)
//
// Normal j = s * noises + k of a realization comes from Philox call j / 4 of stream {seed,
// white_noise, component, realization}: Box-Muller on words (0,1) gives normals 4i (cosine) and
// 4i+1 (sine), on words (2,3) normals 4i+2, 4i+3. Both outputs of each transform are used (one
// log/sqrt per two normals), and the bits of a realization depend on nothing but the key. q, r by differences (Beal Eqs. 45-46) read y_{s-lag}
// from a ring buffer with a moving pointer (the paper's last technique); the process then starts
// `pre_roll` = lag steps before sample 0 so the first output already has a full history.
// POD only: this header is included by the engine and by nvcc.
#pragma once
#include <cstdint>

#include "gustmc/kernels/config.hpp"

namespace gustmc::kernels {

inline constexpr int dryden_max_states = 4;
/// Longest tail-arm delay (samples) of the batch kernel's on-stack ring buffer.
inline constexpr int dryden_max_lag = 512;

struct DrydenChannelCoeffs {
  int states = 1;  ///< K, 1 ... 4
  int noises = 1;  ///< M normals per step: M == K (Cholesky factor) or M == 1 (Beal, innovations)
  float phi[dryden_max_states][dryden_max_states] = {};
  float gamma[dryden_max_states][dryden_max_states] = {};
  float init[dryden_max_states][dryden_max_states] = {};  ///< factor of the stationary covariance
  float out[2][dryden_max_states] = {};                   ///< output rows: main, rate (q or r)
  std::uint32_t component = 0;                           ///< stream component of the noise
};

struct DrydenChannelArgs {
  const DrydenChannelCoeffs* coeffs = nullptr;
  float* out_main = nullptr;  ///< element (n, column) at [n * ld + column]; nullptr: not stored
  float* out_rate = nullptr;  ///< q or r; nullptr: not stored
  bool rate_by_difference = false;  ///< rate = (y_s - y_{s-lag}) * rate_scale, else out[1] . x
  bool main_delayed = false;        ///< canard: main output is y_{s-lag} (the c.g. value)
  int lag = 0;                      ///< 1 ... dryden_max_lag when rate_by_difference
  float rate_scale = 0;             ///< sign / d [1/ft] for differences
  int pre_roll = 0;                 ///< steps run before sample 0 (lag for differences, else 0)
  std::int64_t n_samples = 0;       ///< output samples of this call (rows of out_main / out_rate)
  /// A record in pieces: the output sample of row 0 (0: the record starts here, with the
  /// stationary start and the pre-roll); a later piece continues from `state`.
  std::int64_t sample_begin = 0;
  /// Pieces: the filter state and the delay ring of each vector of columns, [(column -
  /// column_begin) / lanes][states + lag][lanes] floats, written at the end of every call and read
  /// at the start of a later piece; nullptr for a whole record.
  float* state = nullptr;
  std::int64_t ld = 0;
  std::uint64_t seed = 0;
  std::uint64_t first_realization = 0;  ///< realization of buffer column 0
  std::int64_t column_begin = 0;        ///< columns [begin, end) are computed; multiples of lanes
  std::int64_t column_end = 0;
};

/// Arch functor: runs one channel over columns [column_begin, column_end) (single thread; the
/// engine splits columns across OpenMP threads). Defined in dryden_kernel_impl.hpp.
struct DrydenChannelKernel {
  template <class Arch>
  void operator()(Arch, const DrydenChannelArgs& args) const;
};

}  // namespace gustmc::kernels
