#include "gustmc/kernels/realization_rows.hpp"

#include "gustmc/kernels/cpu_dispatch.hpp"

namespace gustmc::kernels {
void realization_sums(CpuArch arch, const float* x, std::int64_t ld, std::int64_t n_samples,
                      std::int64_t r0, std::int64_t r1, double* sum1, double* sum2) {
  dispatch_cpu(arch, RealizationSums{}, x, ld, n_samples, r0, r1, sum1, sum2);
}
void realization_sums_rows16(CpuArch arch, const float* x, std::int64_t ld, std::int64_t n_samples,
                             float* const* dst, double* sum1, double* sum2) {
  dispatch_cpu(arch, RealizationSumsRows16{}, x, ld, n_samples, dst, sum1, sum2);
}
void realization_rows(CpuArch arch, const float* x, std::int64_t ld, std::int64_t n_samples,
                      std::int64_t r0, std::int64_t rows, float* const* dst) {
  dispatch_cpu(arch, RealizationRows{}, x, ld, n_samples, r0, rows, dst);
}
}  // namespace gustmc::kernels
