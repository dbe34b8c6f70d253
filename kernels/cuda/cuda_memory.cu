// CUDA runtime wrappers of cuda_memory.hpp (errors become CudaError with the runtime's text).
#include <cuda_runtime.h>

#include <string>

#include "cuda_check.cuh"
#include "gustmc/kernels/cuda_memory.hpp"

namespace gustmc::kernels::cuda {

void set_device(int device) { check(cudaSetDevice(device), "cudaSetDevice"); }

void* device_malloc(std::size_t bytes) {
  void* p = nullptr;
  check(cudaMalloc(&p, bytes), "cudaMalloc(" + std::to_string(bytes) + " bytes)");
  return p;
}
void device_free(void* p) noexcept {
  if (p != nullptr) (void)cudaFree(p);
}
void* pinned_malloc(std::size_t bytes) {
  void* p = nullptr;
  check(cudaMallocHost(&p, bytes), "cudaMallocHost(" + std::to_string(bytes) + " bytes)");
  return p;
}
void pinned_free(void* p) noexcept {
  if (p != nullptr) (void)cudaFreeHost(p);
}
Stream stream_create() {
  cudaStream_t s = nullptr;
  check(cudaStreamCreateWithFlags(&s, cudaStreamNonBlocking), "cudaStreamCreate");
  return s;
}
void stream_destroy(Stream s) noexcept {
  if (s != nullptr) (void)cudaStreamDestroy(static_cast<cudaStream_t>(s));
}
void stream_sync(Stream s) { check(cudaStreamSynchronize(static_cast<cudaStream_t>(s)), "cudaStreamSynchronize"); }
void copy_h2d_async(void* dst, const void* src, std::size_t bytes, Stream s) {
  check(cudaMemcpyAsync(dst, src, bytes, cudaMemcpyHostToDevice, static_cast<cudaStream_t>(s)),
        "cudaMemcpyAsync(H2D)");
}
void copy_d2h_2d_async(void* dst, std::size_t dpitch, const void* src, std::size_t spitch,
                       std::size_t width, std::size_t rows, Stream s) {
  check(cudaMemcpy2DAsync(dst, dpitch, src, spitch, width, rows, cudaMemcpyDeviceToHost,
                          static_cast<cudaStream_t>(s)),
        "cudaMemcpy2DAsync(D2H)");
}
void copy_d2h(void* dst, const void* src, std::size_t bytes) {
  check(cudaMemcpy(dst, src, bytes, cudaMemcpyDeviceToHost), "cudaMemcpy(D2H)");
}
void copy_h2d(void* dst, const void* src, std::size_t bytes) {
  check(cudaMemcpy(dst, src, bytes, cudaMemcpyHostToDevice), "cudaMemcpy(H2D)");
  // From pageable memory cudaMemcpy may return before the DMA lands, and the launches that read
  // the data run on non-blocking streams (not ordered after the legacy stream): wait here.
  check(cudaDeviceSynchronize(), "cudaDeviceSynchronize after H2D");
}
void device_synchronize() { check(cudaDeviceSynchronize(), "cudaDeviceSynchronize"); }

}  // namespace gustmc::kernels::cuda
