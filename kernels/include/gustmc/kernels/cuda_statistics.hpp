// Host API of the device in-situ statistics (kernels/cuda/cuda_statistics.cu): per realization of a
// component block in device memory ([sample][ld], realizations fastest), the RecordPartials of
// record_statistics_body.hpp, so only these (not the histories) cross PCIe.
#pragma once
#include <cstdint>

#include "gustmc/kernels/cuda_memory.hpp"
#include "gustmc/kernels/record_statistics_body.hpp"

namespace gustmc::kernels::cuda {

/// out[c] = record_statistics of column c (c < columns) of x[n * ld + c], n < n_samples; `levels`
/// (device, n_levels <= record_max_levels) in the signal's unit.
void record_statistics_enqueue(const float* x, std::int64_t n_samples, std::int64_t ld,
                               std::int64_t columns, const double* levels, int n_levels,
                               RecordPartials* out, Stream s);

}  // namespace gustmc::kernels::cuda
