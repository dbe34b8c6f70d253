// The ensemble engine's pass over each granule just generated, while it is in cache: the
// per-realization float64 moments (sums of x and x^2, in sample order, adds and multiplies kept
// separate) and the copy from the SoA layout [sample][ld] to rows [realization][sample] for the
// HDF5 writer. Compiled per CPU arch without FMA contraction, so the sums are the same bits on
// every arch; AVX-512 does 16 realizations per zmm pair and transposes 16 x 16 tiles in registers.
#pragma once
#include <cstdint>

#include "gustmc/kernels/cpu_arch.hpp"

namespace gustmc::kernels {

/// sum1[r], sum2[r] for r in [r0, r1): sum over n of x[n ld + r] and of its square.
void realization_sums(CpuArch arch, const float* x, std::int64_t ld, std::int64_t n_samples,
                      std::int64_t r0, std::int64_t r1, double* sum1, double* sum2);
/// The same for the 16 realizations at x[0 .. 16) (readable) and their rows to dst[0 .. 16)[0 .. N).
void realization_sums_rows16(CpuArch arch, const float* x, std::int64_t ld, std::int64_t n_samples,
                             float* const* dst, double* sum1, double* sum2);
/// Rows of realizations [r0, r0 + rows) (rows <= 16) to dst[i][0 .. N).
void realization_rows(CpuArch arch, const float* x, std::int64_t ld, std::int64_t n_samples,
                      std::int64_t r0, std::int64_t rows, float* const* dst);

/// Arch functors behind the three; operator() is defined in realization_rows_impl.hpp.
struct RealizationSums {
  template <class Arch>
  void operator()(Arch, const float* x, std::int64_t ld, std::int64_t n_samples, std::int64_t r0,
                  std::int64_t r1, double* sum1, double* sum2) const;
};
struct RealizationSumsRows16 {
  template <class Arch>
  void operator()(Arch, const float* x, std::int64_t ld, std::int64_t n_samples, float* const* dst,
                  double* sum1, double* sum2) const;
};
struct RealizationRows {
  template <class Arch>
  void operator()(Arch, const float* x, std::int64_t ld, std::int64_t n_samples, std::int64_t r0,
                  std::int64_t rows, float* const* dst) const;
};

}  // namespace gustmc::kernels
