#include "gustmc/kernels/group_statistics.hpp"

#include "gustmc/kernels/cpu_dispatch.hpp"

namespace gustmc::kernels {
void group_statistics(CpuArch arch, const GroupStatisticsArgs& a) {
  dispatch_cpu(arch, GroupStatistics{}, a);
}
}  // namespace gustmc::kernels
