// Host-side handles of the CUDA runtime for engine code (defined in kernels/cuda/cuda_memory.cu when
// GUSTMC_CUDA is ON): device and pinned host memory, streams. No CUDA types here: a stream is an
// opaque pointer (cudaStream_t), errors are CudaError with the runtime's message.
#pragma once
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>

namespace gustmc::kernels::cuda {

/// A CUDA runtime call failed: "<call>: <cudaGetErrorString>".
class CudaError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using Stream = void*;  ///< cudaStream_t

void set_device(int device);
void* device_malloc(std::size_t bytes);  ///< cudaMalloc; throws CudaError
void device_free(void* p) noexcept;
void* pinned_malloc(std::size_t bytes);  ///< cudaMallocHost (page-locked: async copies overlap)
void pinned_free(void* p) noexcept;
Stream stream_create();                  ///< non-blocking stream
void stream_destroy(Stream s) noexcept;
void stream_sync(Stream s);              ///< waits, then reports any error of the stream's work
void copy_h2d_async(void* dst_device, const void* src_host, std::size_t bytes, Stream s);
/// rows of `width` bytes: dst rows dpitch apart (host), src rows spitch apart (device).
void copy_d2h_2d_async(void* dst_host, std::size_t dpitch, const void* src_device, std::size_t spitch,
                       std::size_t width, std::size_t rows, Stream s);
void copy_d2h(void* dst_host, const void* src_device, std::size_t bytes);
void copy_h2d(void* dst_device, const void* src_host, std::size_t bytes);  ///< complete on return
void device_synchronize();

/// Owning device array (plan-style: allocated once, freed on destruction).
template <class T>
class DeviceArray {
 public:
  DeviceArray() = default;
  explicit DeviceArray(std::size_t n) : p_(n ? static_cast<T*>(device_malloc(n * sizeof(T))) : nullptr), n_(n) {}
  DeviceArray(DeviceArray&& o) noexcept : p_(std::exchange(o.p_, nullptr)), n_(std::exchange(o.n_, 0)) {}
  DeviceArray& operator=(DeviceArray&& o) noexcept {
    std::swap(p_, o.p_);
    std::swap(n_, o.n_);
    return *this;
  }
  DeviceArray(const DeviceArray&) = delete;
  DeviceArray& operator=(const DeviceArray&) = delete;
  ~DeviceArray() { device_free(p_); }
  T* get() const noexcept { return p_; }
  std::size_t size() const noexcept { return n_; }

 private:
  T* p_ = nullptr;
  std::size_t n_ = 0;
};

/// Owning page-locked host array.
template <class T>
class PinnedArray {
 public:
  PinnedArray() = default;
  explicit PinnedArray(std::size_t n) : p_(n ? static_cast<T*>(pinned_malloc(n * sizeof(T))) : nullptr), n_(n) {}
  PinnedArray(PinnedArray&& o) noexcept : p_(std::exchange(o.p_, nullptr)), n_(std::exchange(o.n_, 0)) {}
  PinnedArray& operator=(PinnedArray&& o) noexcept {
    std::swap(p_, o.p_);
    std::swap(n_, o.n_);
    return *this;
  }
  PinnedArray(const PinnedArray&) = delete;
  PinnedArray& operator=(const PinnedArray&) = delete;
  ~PinnedArray() { pinned_free(p_); }
  T* get() const noexcept { return p_; }
  std::size_t size() const noexcept { return n_; }

 private:
  T* p_ = nullptr;
  std::size_t n_ = 0;
};

/// Owning stream.
class StreamHandle {
 public:
  StreamHandle() : s_(stream_create()) {}
  StreamHandle(StreamHandle&& o) noexcept : s_(std::exchange(o.s_, nullptr)) {}
  StreamHandle& operator=(StreamHandle&& o) noexcept {
    std::swap(s_, o.s_);
    return *this;
  }
  StreamHandle(const StreamHandle&) = delete;
  StreamHandle& operator=(const StreamHandle&) = delete;
  ~StreamHandle() { stream_destroy(s_); }
  Stream get() const noexcept { return s_; }

 private:
  Stream s_ = nullptr;
};

}  // namespace gustmc::kernels::cuda
