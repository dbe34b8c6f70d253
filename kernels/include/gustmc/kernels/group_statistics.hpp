// Per-realization statistics of one group of 16 realizations in the SoA layout (sample k of lane g
// at base[k ld + g]): moments, extremes, level crossings and lagged products, accumulated over the
// samples in order, each lane on its own, so a realization's numbers do not depend on its group.
// The engine (ComponentStatistics) validates and owns the buffers; this is the hot loop only,
// compiled per CPU arch (with -ffp-contract=off: the same bits on every arch).
#pragma once
#include <cstdint>

#include "gustmc/kernels/cpu_arch.hpp"

namespace gustmc::kernels {

inline constexpr int statistics_group = 16;  ///< lanes per group (one zmm of floats)

struct GroupStatisticsArgs {
  const float* base = nullptr;  ///< sample 0 of lane 0; 16 lanes readable at every sample
  std::int64_t n = 0;           ///< samples
  std::int64_t ld = 0;          ///< floats between consecutive samples
  /// Crossing levels as floats, each the smallest float >= the level y: then a < y <=> a < yc,
  /// b >= y <=> b >= yc, a > -y <=> a > -yc, b <= -y <=> b <= -yc exactly for float data.
  const float* levels = nullptr;
  int n_levels = 0;
  double* s1 = nullptr;  ///< [16] sums of x, x^2, x^3, x^4 (double)
  double* s2 = nullptr;
  double* s3 = nullptr;
  double* s4 = nullptr;
  float* max = nullptr;  ///< [16]
  float* min = nullptr;
  std::int32_t* up = nullptr;    ///< [n_levels][16]: x_k < y <= x_{k+1}
  std::int32_t* down = nullptr;  ///< [n_levels][16]: x_k > -y >= x_{k+1}
  double* lagged = nullptr;      ///< [lags][16] sums of x_k x_{k+l}, or nullptr
  std::int64_t lags = 0;
  /// A record in pieces: nullptr for the first piece; for a later one the last sample of the
  /// piece before (16 lanes). The outputs then hold the record so far and are added to (sums
  /// continued in sample order, extremes merged, the pair prev -> base[0] counted): the same bits
  /// as one call over the whole record when every piece but the last is a multiple of 256 rows.
  /// No lagged products in pieces (lagged must be nullptr).
  const float* prev = nullptr;
};

/// Fills (overwrites) every output of `a`, or adds to them when a.prev is set.
void group_statistics(CpuArch arch, const GroupStatisticsArgs& a);

/// Arch functor behind group_statistics; operator() is defined in group_statistics_impl.hpp.
struct GroupStatistics {
  template <class Arch>
  void operator()(Arch, const GroupStatisticsArgs& a) const;
};

}  // namespace gustmc::kernels
