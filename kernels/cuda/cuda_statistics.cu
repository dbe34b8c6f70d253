// Device in-situ statistics: record_statistics_body.hpp, one thread per realization column (reads of
// one sample row are coalesced across the warp).
#include <cuda_runtime.h>

#include "cuda_check.cuh"
#include "gustmc/kernels/cuda_statistics.hpp"

namespace gustmc::kernels::cuda {
namespace {

__global__ void record_statistics_kernel(const float* x, std::int64_t n_samples, std::int64_t ld,
                                         std::int64_t columns, const double* levels, int n_levels,
                                         RecordPartials* out) {
  const std::int64_t c = blockIdx.x * static_cast<std::int64_t>(blockDim.x) + threadIdx.x;
  if (c >= columns) return;
  record_statistics<float>(x + c, n_samples, ld, levels, n_levels, out[c]);
}

}  // namespace

void record_statistics_enqueue(const float* x, std::int64_t n_samples, std::int64_t ld,
                               std::int64_t columns, const double* levels, int n_levels,
                               RecordPartials* out, Stream s) {
  if (columns <= 0) return;
  if (n_levels < 0 || n_levels > record_max_levels)
    throw CudaError("record_statistics_enqueue: " + std::to_string(n_levels) + " levels is outside [0, " +
                    std::to_string(record_max_levels) + "]");
  // One warp per block: a chunk holds a few thousand columns, and the per-record loops are
  // latency-bound, so they are spread over every SM instead of filling a few.
  record_statistics_kernel<<<blocks_for(columns, 32), 32, 0, static_cast<cudaStream_t>(s)>>>(
      x, n_samples, ld, columns, levels, n_levels, out);
  check_launch("record_statistics_kernel");
}

}  // namespace gustmc::kernels::cuda
