// The loads response (lti_kernel.hpp's recursion) for one group of 16 realizations with the
// state in SIMD registers: x_{k+1} = Phi x_k + Gamma0 g_k + Gamma1 (g_{k+1} - g_k),
// y_k = C x_k + D g_k, every sum in lti_response's order, so the bits are lti_response's (its
// TU has no FMA contraction; this one is compiled with -ffp-contract=off). Compiled per CPU arch.
#pragma once
#include <cstdint>

#include "gustmc/kernels/cpu_arch.hpp"
#include "gustmc/kernels/lti_kernel.hpp"

namespace gustmc::kernels {

/// States the register form holds (1 ... lti_group_max_states; larger models use lti_response).
inline constexpr int lti_group_max_states = 8;
inline constexpr int lti_group_max_inputs = 6;

struct LtiGroupArgs {
  const LtiMatrices* s = nullptr;
  const float* const* in = nullptr;  ///< in[j]: sample 0 of input j, lane 0 of the group
  float* const* out = nullptr;       ///< out[i]: sample 0 of output i, lane 0 of the group
  std::int64_t n_samples = 0;
  std::int64_t ld = 0;               ///< floats between samples (16 lanes readable at each)
  double* x = nullptr;               ///< [n][x_ld] state of the 16 lanes: in at sample 0, out at the last
  std::int64_t x_ld = 16;
};

/// True when lti_group runs this model (s.n <= lti_group_max_states, s.m <= lti_group_max_inputs).
bool lti_group_supported(const LtiMatrices& s);
void lti_group(CpuArch arch, const LtiGroupArgs& a);

struct LtiGroup {
  template <class Arch>
  void operator()(Arch, const LtiGroupArgs& a) const;
};

}  // namespace gustmc::kernels
