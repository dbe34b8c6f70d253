#include "gustmc/kernels/lti_group.hpp"

#include "gustmc/kernels/cpu_dispatch.hpp"

namespace gustmc::kernels {
bool lti_group_supported(const LtiMatrices& s) {
  return s.n >= 1 && s.n <= lti_group_max_states && s.m >= 1 && s.m <= lti_group_max_inputs;
}
void lti_group(CpuArch arch, const LtiGroupArgs& a) { dispatch_cpu(arch, LtiGroup{}, a); }
}  // namespace gustmc::kernels
