// Error check shared by the .cu launchers (private to kernels/cuda).
#pragma once
#include <cuda_runtime.h>

#include <string>

#include "gustmc/kernels/cuda_memory.hpp"

namespace gustmc::kernels::cuda {

inline void check(cudaError_t e, const std::string& what) {
  if (e != cudaSuccess) throw CudaError(what + ": " + cudaGetErrorString(e));
}
/// After a launch: configuration errors are reported at once, execution errors at the next sync.
inline void check_launch(const char* kernel) { check(cudaGetLastError(), std::string("launch ") + kernel); }

inline unsigned blocks_for(std::int64_t n, int threads) {
  return static_cast<unsigned>((n + threads - 1) / threads);
}

}  // namespace gustmc::kernels::cuda
