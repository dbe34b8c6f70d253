// Host API of the device in-situ analysis bodies (kernels/cuda/cuda_analysis.cu) beyond the record
// partials of cuda_statistics.hpp: the loads response (lti_body.hpp), lagged-product sums
// (acov_body.hpp) and Welch bin sums (welch_segments_body.hpp + batched cuFFT R2C in float), each
// over the realization columns of a block in device memory ([sample][ld], realizations fastest).
// No CUDA types (cuFFT plans live behind WelchBatch's pimpl).
#pragma once
#include <cstdint>
#include <memory>

#include "gustmc/kernels/cuda_memory.hpp"
#include "gustmc/kernels/lti_body.hpp"

namespace gustmc::kernels::cuda {

/// out[c * lags + l] = lagged_product_sum(column c, lag l) for c < columns, l < lags (<= n).
void lagged_products_enqueue(const float* x, std::int64_t n, std::int64_t ld, std::int64_t columns,
                             std::int64_t lags, double* out, Stream s);

/// One thread per realization column: lti_record over columns [0, columns). Matrices and the in/out
/// rows are device pointers; m <= lti_max_inputs, p <= lti_max_outputs, n <= lti_max_states.
struct LtiDeviceArgs {
  LtiMatrices matrices;
  const float* in[lti_max_inputs] = {};
  float* out[lti_max_outputs] = {};
  std::int64_t n_samples = 0, ld = 0, columns = 0;
};
void lti_enqueue(const LtiDeviceArgs& a, Stream s);

/// Welch bin sums of records of n samples, `batch_records` records per batched cuFFT R2C call
/// (segments of `segment` samples, Hann window, 50 % overlap). A plan: cuFFT plan and workspaces
/// allocated once; enqueue is not reentrant (one per stream).
class WelchBatch {
 public:
  WelchBatch(std::int64_t segment, std::int64_t n, std::int64_t batch_records);
  ~WelchBatch();
  WelchBatch(const WelchBatch&) = delete;
  WelchBatch& operator=(const WelchBatch&) = delete;
  std::int64_t segments() const noexcept;  ///< per record
  std::int64_t bins() const noexcept;      ///< segment / 2 + 1
  std::int64_t batch_records() const noexcept;
  /// bins_out[c * bins() + k] = welch bin sum k of column c of x (device, [n][ld]), c < columns.
  void enqueue(const float* x, std::int64_t ld, std::int64_t columns, double* bins_out, Stream s) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gustmc::kernels::cuda
