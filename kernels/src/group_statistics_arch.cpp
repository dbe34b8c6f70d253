// Per-arch group statistics (instantiated once per GUSTMC_CPU_ARCHS entry).
#include "gustmc/kernels/arch_tu.hpp"
#include "gustmc/kernels/group_statistics_impl.hpp"

namespace gustmc::kernels {
template void GroupStatistics::operator()(this_arch, const GroupStatisticsArgs&) const;
}  // namespace gustmc::kernels
