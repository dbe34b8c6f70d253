// Shared pieces of the benchmark programs: the arch in every result's context, aligned buffers.
#pragma once
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>
#include <utility>

#include "gustmc/kernels/cpu_arch.hpp"
#include "gustmc/mil_spec.hpp"

namespace gustmc::bench {

/// Records the CPU kernel arch (default_cpu_arch(), GUSTMC_CPU_ARCH honoured) in the context.
inline const bool arch_context_added = [] {
  benchmark::AddCustomContext("gustmc_arch",
                              std::string(kernels::cpu_arch_name(kernels::default_cpu_arch())));
  return true;
}();

/// The benchmarks' turbulence: medium/high altitude (5,000 ft, 500 ft/s, b = 100 ft), isotropic
/// sigma [ft/s], L = 1750 ft (Dryden) or 2500 ft (von Karman), the exact von Karman constant.
inline TurbulenceParameters design_point(Model m, double sigma_fps) {
  TurbulenceParameters t{};
  t.model = m;
  t.spec = SpecForm::mil_f_8785c;
  t.regime = AltitudeRegime::medium_high;
  t.altitude_ft = 5000;
  t.airspeed_fps = 500;
  t.wingspan_ft = 100;
  t.sigma_u_fps = t.sigma_v_fps = t.sigma_w_fps = sigma_fps;
  t.L_u_ft = t.L_v_ft = t.L_w_ft = m == Model::dryden ? 1750.0 : 2500.0;
  t.vk_constant = VonKarmanConstant::exact;
  return t;
}

/// 64-byte aligned, zero-initialised buffer of n values (SoA outputs of the plans).
template <class T>
struct AlignedBuf {
  T* p = nullptr;
  explicit AlignedBuf(std::size_t n) {
    p = static_cast<T*>(std::aligned_alloc(64, ((n * sizeof(T) + 63) / 64) * 64));
    for (std::size_t i = 0; i < n; ++i) p[i] = T{};
  }
  AlignedBuf(AlignedBuf&& o) noexcept : p(std::exchange(o.p, nullptr)) {}
  AlignedBuf(const AlignedBuf&) = delete;
  AlignedBuf& operator=(const AlignedBuf&) = delete;
  ~AlignedBuf() { std::free(p); }
};

}  // namespace gustmc::bench
