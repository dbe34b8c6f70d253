// Dryden and noise launchers: dryden_body.hpp with V = float, U = std::uint32_t, one thread per
// realization column (the CPU's G = 1 path: the same per-lane arithmetic, so the same bits as the
// FMA CPU archs).
#include <cuda_runtime.h>

#include "cuda_check.cuh"
#include "gustmc/kernels/cuda_dryden.hpp"
#include "gustmc/kernels/dryden_body.hpp"

namespace gustmc::kernels::cuda {
namespace {

constexpr int dryden_threads = 128;

template <int K, int M, bool Diff>
__global__ void __launch_bounds__(dryden_threads) dryden_kernel(DrydenChannelArgs a, DrydenChannelCoeffs cf) {
  a.coeffs = &cf;  // read once into registers by the body
  const std::int64_t col = a.column_begin + blockIdx.x * static_cast<std::int64_t>(blockDim.x) + threadIdx.x;
  if (col >= a.column_end) return;
  dryden_channel_groups<float, std::uint32_t, K, M, 1, Diff>(a, col);
}

template <int K, int M>
void launch(const DrydenChannelArgs& a, cudaStream_t st) {
  const unsigned blocks = blocks_for(a.column_end - a.column_begin, dryden_threads);
  if (a.rate_by_difference) {
    if constexpr (M == 1) {
      dryden_kernel<K, M, true><<<blocks, dryden_threads, 0, st>>>(a, *a.coeffs);
      return check_launch("dryden_kernel (differences)");
    }
  }
  dryden_kernel<K, M, false><<<blocks, dryden_threads, 0, st>>>(a, *a.coeffs);
  check_launch("dryden_kernel");
}

__global__ void philox_words_kernel(NoiseFillArgs a, std::uint32_t* out) {
  const std::int64_t col = blockIdx.x * static_cast<std::int64_t>(blockDim.x) + threadIdx.x;
  if (col < a.columns) philox_words_vector<std::uint32_t>(a, col, out);
}
__global__ void normal_fill_kernel(NoiseFillArgs a, float* out) {
  const std::int64_t col = blockIdx.x * static_cast<std::int64_t>(blockDim.x) + threadIdx.x;
  if (col < a.columns) normal_fill_groups<float, std::uint32_t, 1>(a, col, out);
}

}  // namespace

void dryden_channel_enqueue(const DrydenChannelArgs& a, Stream s) {
  if (a.column_end <= a.column_begin) return;
  const auto st = static_cast<cudaStream_t>(s);
  const int K = a.coeffs->states, M = a.coeffs->noises;
  if (M == 1) {
    switch (K) {
      case 1: return launch<1, 1>(a, st);
      case 2: return launch<2, 1>(a, st);
      case 3: return launch<3, 1>(a, st);
      case 4: return launch<4, 1>(a, st);
      default: break;
    }
  } else if (M == K) {
    switch (K) {
      case 2: return launch<2, 2>(a, st);
      case 3: return launch<3, 3>(a, st);
      case 4: return launch<4, 4>(a, st);
      default: break;
    }
  }
  throw CudaError("dryden_channel_enqueue: unsupported filter order (states " + std::to_string(K) +
                  ", noises " + std::to_string(M) + ")");
}

void philox_words_enqueue(const NoiseFillArgs& a, std::uint32_t* out, Stream s) {
  if (a.columns <= 0) return;
  philox_words_kernel<<<blocks_for(a.columns, 128), 128, 0, static_cast<cudaStream_t>(s)>>>(a, out);
  check_launch("philox_words_kernel");
}
void normal_fill_enqueue(const NoiseFillArgs& a, float* out, Stream s) {
  if (a.columns <= 0) return;
  normal_fill_kernel<<<blocks_for(a.columns, 128), 128, 0, static_cast<cudaStream_t>(s)>>>(a, out);
  check_launch("normal_fill_kernel");
}

}  // namespace gustmc::kernels::cuda
