// CUDA device discovery (defined in kernels/cuda/cuda_device.cu when GUSTMC_CUDA is ON).
// No CUDA types here: engine code includes this header.
#pragma once
#include <string>

namespace gustmc::kernels {

/// Number of usable CUDA devices; 0 when the driver or a device is missing (never throws).
int cuda_device_count() noexcept;
/// "NVIDIA H100 80GB HBM3 (sm_90, 132 SMs)" or the CUDA error text.
std::string cuda_device_description(int device);

}  // namespace gustmc::kernels

namespace gustmc::kernels {

/// Streaming multiprocessors and the peak SM clock [kHz] of `device` (0 when unavailable): the
/// FP32 FMA peak of the benchmarks is 128 lanes x 2 flops x SMs x clock.
int cuda_device_sm_count(int device) noexcept;
int cuda_device_clock_khz(int device) noexcept;

}  // namespace gustmc::kernels
