// Lagged-product sums of one record for the autocovariance of the in-situ analysis, written once for
// the CPU scalar path and for one CUDA thread per (record, lag):
//   acc_l = sum_{k = 0}^{n - 1 - l} x_k x_{k+l}   (each factor widened to double, sums in k order)
// which is exactly the sum group_statistics_impl.hpp accumulates for lag l (its loop runs k outer
// and l inner, but each acc[l] still receives its terms in increasing k), so the bits are the same
// when neither side contracts the multiply-add (CPU: -ffp-contract=off; nvcc: --fmad=false). The
// unbiased estimate is acc_l / (n - l) (ComponentStatistics::compute_records), done by the caller.
#pragma once
#include <cstdint>

#include "gustmc/kernels/config.hpp"

namespace gustmc::kernels {

/// Lags 0 ... lags-1 need lags <= n.
template <class T>
GUSTMC_HD inline double lagged_product_sum(const T* x, std::int64_t n, std::int64_t stride,
                                           std::int64_t lag) {
  double acc = 0.0;
  for (std::int64_t k = 0; k + lag < n; ++k)
    acc += static_cast<double>(x[k * stride]) * static_cast<double>(x[(k + lag) * stride]);
  return acc;
}

}  // namespace gustmc::kernels
