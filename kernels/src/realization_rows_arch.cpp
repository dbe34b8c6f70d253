// Per-arch realization sums and rows (instantiated once per GUSTMC_CPU_ARCHS entry).
#include "gustmc/kernels/arch_tu.hpp"
#include "gustmc/kernels/realization_rows_impl.hpp"

namespace gustmc::kernels {
template void RealizationSums::operator()(this_arch, const float*, std::int64_t, std::int64_t,
                                          std::int64_t, std::int64_t, double*, double*) const;
template void RealizationSumsRows16::operator()(this_arch, const float*, std::int64_t, std::int64_t,
                                                float* const*, double*, double*) const;
template void RealizationRows::operator()(this_arch, const float*, std::int64_t, std::int64_t,
                                          std::int64_t, std::int64_t, float* const*) const;
}  // namespace gustmc::kernels
