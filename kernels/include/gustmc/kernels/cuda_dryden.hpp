// Host API of the Dryden kernels and of the Philox noise on the GPU (kernels/cuda/cuda_dryden.cu):
// one thread per realization column runs dryden_body.hpp with V = float, U = std::uint32_t.
#pragma once
#include <cstdint>

#include "gustmc/kernels/cuda_memory.hpp"
#include "gustmc/kernels/dryden_kernel.hpp"
#include "gustmc/kernels/dryden_noise.hpp"

namespace gustmc::kernels::cuda {

/// One channel, columns [a.column_begin, a.column_end) of device buffers a.out_main / a.out_rate;
/// a.coeffs points at HOST memory (the coefficients travel as a kernel argument).
void dryden_channel_enqueue(const DrydenChannelArgs& a, Stream s);

/// Philox words / fp32 normals of dryden_noise.hpp into a device buffer (out[row * ld + column]).
void philox_words_enqueue(const NoiseFillArgs& a, std::uint32_t* out, Stream s);
void normal_fill_enqueue(const NoiseFillArgs& a, float* out, Stream s);

}  // namespace gustmc::kernels::cuda
