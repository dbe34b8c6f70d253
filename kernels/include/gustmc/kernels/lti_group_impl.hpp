// Definition of LtiGroup (only kernels/src/lti_group_arch.cpp includes it): 16 lanes as
// 16 / D::size batches of doubles, N states in registers.
#pragma once
#include <xsimd/xsimd.hpp>

#include "gustmc/kernels/float_widening.hpp"
#include "gustmc/kernels/lti_group.hpp"

namespace gustmc::kernels {
namespace lti_detail {

template <class Arch, int N>
inline void run(const LtiGroupArgs& a) {
  using D = xsimd::batch<double, Arch>;
  constexpr int ND = 16 / int(D::size);
  const LtiMatrices& s = *a.s;
  const int m = s.m, p = s.p;
  D x[N][ND], g0[lti_group_max_inputs][ND], g1[lti_group_max_inputs][ND];
  for (int i = 0; i < N; ++i)
    for (int v = 0; v < ND; ++v) x[i][v] = D::load_unaligned(a.x + i * a.x_ld + v * int(D::size));
  for (int j = 0; j < m; ++j)
    for (int v = 0; v < ND; ++v) g0[j][v] = load_widened<Arch>(a.in[j] + v * int(D::size));
  for (std::int64_t k = 0; k < a.n_samples; ++k) {
    // y_k = C x_k + D g_k
    for (int i = 0; i < p; ++i)
      for (int v = 0; v < ND; ++v) {
        D acc(0.0);
        for (int j = 0; j < N; ++j) acc = acc + D(s.C[i * N + j]) * x[j][v];
        for (int j = 0; j < m; ++j) acc = acc + D(s.D[i * m + j]) * g0[j][v];
        store_narrowed<Arch>(a.out[i] + k * a.ld + v * int(D::size), acc);
      }
    if (k + 1 == a.n_samples) break;
    // x_{k+1} = Phi x_k + Gamma0 g_k + Gamma1 (g_{k+1} - g_k)
    for (int j = 0; j < m; ++j)
      for (int v = 0; v < ND; ++v) g1[j][v] = load_widened<Arch>(a.in[j] + (k + 1) * a.ld + v * int(D::size));
    D next[N][ND];
    for (int i = 0; i < N; ++i)
      for (int v = 0; v < ND; ++v) {
        D acc(0.0);
        for (int j = 0; j < N; ++j) acc = acc + D(s.Phi[i * N + j]) * x[j][v];
        for (int j = 0; j < m; ++j)
          acc = acc + (D(s.Gamma0[i * m + j]) * g0[j][v] + D(s.Gamma1[i * m + j]) * (g1[j][v] - g0[j][v]));
        next[i][v] = acc;
      }
    for (int i = 0; i < N; ++i)
      for (int v = 0; v < ND; ++v) x[i][v] = next[i][v];
    for (int j = 0; j < m; ++j)
      for (int v = 0; v < ND; ++v) g0[j][v] = g1[j][v];
  }
  for (int i = 0; i < N; ++i)
    for (int v = 0; v < ND; ++v) x[i][v].store_unaligned(a.x + i * a.x_ld + v * int(D::size));
}

}  // namespace lti_detail

template <class Arch>
void LtiGroup::operator()(Arch, const LtiGroupArgs& a) const {
  switch (a.s->n) {
    case 1: return lti_detail::run<Arch, 1>(a);
    case 2: return lti_detail::run<Arch, 2>(a);
    case 3: return lti_detail::run<Arch, 3>(a);
    case 4: return lti_detail::run<Arch, 4>(a);
    case 5: return lti_detail::run<Arch, 5>(a);
    case 6: return lti_detail::run<Arch, 6>(a);
    case 7: return lti_detail::run<Arch, 7>(a);
    case 8: return lti_detail::run<Arch, 8>(a);
    default: return;  // lti_group_supported is false: the caller runs lti_response
  }
}

}  // namespace gustmc::kernels
