// The discrete LTI response of one realization (the loads model), for one CUDA thread per
// realization and the CPU scalar tests: x_{k+1} = Phi x_k + Gamma0 g_k + Gamma1 (g_{k+1} - g_k),
// y_k = C x_k + D g_k (first-order hold, loads_model.hpp), starting from rest.
// Every sum is formed in the order of lti_kernel.hpp's lti_response (C x before D g; Phi x, then
// per input Gamma0 g0 + Gamma1 (g1 - g0) added as one term), state in double, inputs widened from
// float, outputs rounded to float once: with no multiply-add contraction on either side (nvcc
// --fmad=false; the engine's baseline x86-64 build has no FMA) the outputs are the CPU's bits.
#pragma once
#include <cstdint>

#include "gustmc/kernels/config.hpp"
#include "gustmc/kernels/lti_kernel.hpp"

namespace gustmc::kernels {

/// Largest model the per-thread body holds (state in registers / local memory).
inline constexpr int lti_max_states = 32;
inline constexpr int lti_max_inputs = 6;
inline constexpr int lti_max_outputs = 16;

/// One record: in[j][k * stride] (j < s.m), out[i][k * stride] (i < s.p), k < n_samples; s.n <=
/// lti_max_states (checked by the caller at plan time). States = N when N > 0 (then s.n == N and the
/// state lives in registers on the device), s.n otherwise; the same operations either way.
template <int N = 0>
GUSTMC_HD inline void lti_record(const LtiMatrices& s, const float* const* in, float* const* out,
                                 std::int64_t n_samples, std::int64_t stride) {
  constexpr int cap = N > 0 ? N : lti_max_states;
  const int n = N > 0 ? N : s.n;
  double x[cap], next[cap];
  for (int i = 0; i < n; ++i) x[i] = 0.0;
  for (std::int64_t k = 0; k < n_samples; ++k) {
    for (int i = 0; i < s.p; ++i) {
      double acc = 0.0;
      for (int j = 0; j < n; ++j) acc += s.C[i * n + j] * x[j];
      for (int j = 0; j < s.m; ++j) acc += s.D[i * s.m + j] * double(in[j][k * stride]);
      out[i][k * stride] = static_cast<float>(acc);
    }
    if (k + 1 == n_samples) break;
    for (int i = 0; i < n; ++i) {
      double acc = 0.0;
      for (int j = 0; j < n; ++j) acc += s.Phi[i * n + j] * x[j];
      for (int j = 0; j < s.m; ++j) {
        const double g0 = in[j][k * stride], g1 = in[j][(k + 1) * stride];
        acc += s.Gamma0[i * s.m + j] * g0 + s.Gamma1[i * s.m + j] * (g1 - g0);
      }
      next[i] = acc;
    }
    for (int i = 0; i < n; ++i) x[i] = next[i];
  }
}

}  // namespace gustmc::kernels
