// Per-arch loads response of a 16-realization group (instantiated once per GUSTMC_CPU_ARCHS entry).
#include "gustmc/kernels/arch_tu.hpp"
#include "gustmc/kernels/lti_group_impl.hpp"

namespace gustmc::kernels {
template void LtiGroup::operator()(this_arch, const LtiGroupArgs&) const;
}  // namespace gustmc::kernels
