// Device in-situ analysis: the loads response, lagged products and Welch bin sums, each the GUSTMC_HD
// body of kernels/include/gustmc/kernels (also run on the CPU scalar path by
// tests/test_cuda_statistics_bodies.cpp). Built with --fmad=false: no contraction, the CPU's order.
#include <cuda_runtime.h>
#include <cufft.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "cuda_check.cuh"
#include "gustmc/kernels/acov_body.hpp"
#include "gustmc/kernels/cuda_analysis_kernels.hpp"
#include "gustmc/kernels/welch_segments_body.hpp"

namespace gustmc::kernels::cuda {
namespace {

void check_fft(cufftResult r, const char* what) {
  if (r != CUFFT_SUCCESS) throw CudaError(std::string(what) + ": cuFFT error " + std::to_string(int(r)));
}

// Columns on x (coalesced reads of one sample row), lags on y; out[c * lags + l] (record-major:
// the host takes each record's lags as one contiguous run).
__global__ void lagged_products_kernel(const float* x, std::int64_t n, std::int64_t ld,
                                       std::int64_t columns, std::int64_t lag0, std::int64_t lags,
                                       double* out) {
  const std::int64_t c = blockIdx.x * static_cast<std::int64_t>(blockDim.x) + threadIdx.x;
  const std::int64_t l = lag0 + blockIdx.y;
  if (c >= columns) return;
  out[c * lags + l] = lagged_product_sum<float>(x + c, n, ld, l);
}

template <int N>
__global__ void lti_kernel(LtiDeviceArgs a) {
  const std::int64_t c = blockIdx.x * static_cast<std::int64_t>(blockDim.x) + threadIdx.x;
  if (c >= a.columns) return;
  const float* in[lti_max_inputs];
  float* out[lti_max_outputs];
  for (int j = 0; j < a.matrices.m; ++j) in[j] = a.in[j] + c;
  for (int i = 0; i < a.matrices.p; ++i) out[i] = a.out[i] + c;
  lti_record<N>(a.matrices, in, out, a.n_samples, a.ld);
}

// One thread per windowed sample, j fastest: the writes of one segment are contiguous.
__global__ void welch_gather_kernel(const float* x, std::int64_t ld, std::int64_t columns,
                                    const float* window, std::int64_t segment, std::int64_t segments,
                                    float* out) {
  const std::int64_t i = blockIdx.x * static_cast<std::int64_t>(blockDim.x) + threadIdx.x;
  const std::int64_t per_record = segments * segment;
  if (i >= columns * per_record) return;
  const std::int64_t c = i / per_record, rem = i - c * per_record;
  const std::int64_t s = rem / segment, j = rem - s * segment;
  out[i] = welch_windowed_sample<float>(x + c, ld, window, segment, s, j);
}

// One thread per (record, bin), bins fastest: reads of a segment's spectrum and writes of the
// record's sums out[c * bins + k] are both contiguous across the warp.
__global__ void welch_bins_kernel(const float* spectra, std::int64_t columns, std::int64_t segments,
                                  std::int64_t bins, double* out) {
  const std::int64_t i = blockIdx.x * static_cast<std::int64_t>(blockDim.x) + threadIdx.x;
  if (i >= columns * bins) return;
  const std::int64_t c = i / bins, k = i - c * bins;
  out[i] = welch_bin_sum(spectra + 2 * c * segments * bins, segments, bins, k);
}

}  // namespace

void lagged_products_enqueue(const float* x, std::int64_t n, std::int64_t ld, std::int64_t columns,
                             std::int64_t lags, double* out, Stream s) {
  if (columns <= 0 || lags <= 0) return;
  if (lags > n) throw CudaError("lagged_products_enqueue: " + std::to_string(lags) + " lags is outside [1, n]");
  for (std::int64_t l0 = 0; l0 < lags; l0 += 65535) {  // grid.y <= 65535
    const dim3 grid(blocks_for(columns, 128), static_cast<unsigned>(std::min<std::int64_t>(65535, lags - l0)));
    lagged_products_kernel<<<grid, 128, 0, static_cast<cudaStream_t>(s)>>>(x, n, ld, columns, l0, lags, out);
    check_launch("lagged_products_kernel");
  }
}

void lti_enqueue(const LtiDeviceArgs& a, Stream s) {
  if (a.columns <= 0) return;
  if (a.matrices.n < 0 || a.matrices.n > lti_max_states || a.matrices.m < 0 ||
      a.matrices.m > lti_max_inputs || a.matrices.p < 0 || a.matrices.p > lti_max_outputs)
    throw CudaError("lti_enqueue: model of " + std::to_string(a.matrices.n) + " states, " +
                    std::to_string(a.matrices.m) + " inputs, " + std::to_string(a.matrices.p) +
                    " outputs exceeds the device body's limits");
  // one warp per block: spread the few thousand latency-bound records of a chunk over every SM;
  // small models with their state count fixed at compile time (state in registers, same bits)
  const auto st = static_cast<cudaStream_t>(s);
  const unsigned blocks = blocks_for(a.columns, 32);
  switch (a.matrices.n) {
    case 1: lti_kernel<1><<<blocks, 32, 0, st>>>(a); break;
    case 2: lti_kernel<2><<<blocks, 32, 0, st>>>(a); break;
    case 3: lti_kernel<3><<<blocks, 32, 0, st>>>(a); break;
    case 4: lti_kernel<4><<<blocks, 32, 0, st>>>(a); break;
    case 5: lti_kernel<5><<<blocks, 32, 0, st>>>(a); break;
    case 6: lti_kernel<6><<<blocks, 32, 0, st>>>(a); break;
    case 8: lti_kernel<8><<<blocks, 32, 0, st>>>(a); break;
    default: lti_kernel<0><<<blocks, 32, 0, st>>>(a); break;
  }
  check_launch("lti_kernel");
}

struct WelchBatch::Impl {
  std::int64_t segment = 0, segments = 0, bins = 0, batch = 0;
  cufftHandle plan = 0;
  bool has_plan = false;
  DeviceArray<float> window, in;
  DeviceArray<float> spectra;  // cufftComplex [batch * segments][bins], as interleaved floats
  ~Impl() {
    if (has_plan) cufftDestroy(plan);
  }
};

WelchBatch::WelchBatch(std::int64_t segment, std::int64_t n, std::int64_t batch_records)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.segment = segment;
  m.segments = welch_segment_count(n, segment);
  m.bins = segment / 2 + 1;
  m.batch = batch_records;
  if (segment < 8 || segment % 2 != 0 || m.segments <= 0 || batch_records <= 0 ||
      m.batch * m.segments > (std::int64_t(1) << 30) / segment)
    throw CudaError("WelchBatch: segment " + std::to_string(segment) + ", record " + std::to_string(n) +
                    ", batch " + std::to_string(batch_records) + " is not a valid batched Welch plan");
  // The window of WelchPsd (welch_psd.cpp): computed in double, rounded to float once.
  std::vector<float> w(static_cast<std::size_t>(segment));
  for (std::int64_t j = 0; j < segment; ++j)
    w[static_cast<std::size_t>(j)] = static_cast<float>(
        0.5 * (1.0 - std::cos(2.0 * 3.14159265358979323846 * double(j) / double(segment))));
  m.window = DeviceArray<float>(w.size());
  copy_h2d(m.window.get(), w.data(), w.size() * sizeof(float));
  const std::int64_t transforms = m.batch * m.segments;
  m.in = DeviceArray<float>(static_cast<std::size_t>(transforms * segment));
  m.spectra = DeviceArray<float>(static_cast<std::size_t>(2 * transforms * m.bins));
  int len = static_cast<int>(segment);
  check_fft(cufftPlanMany(&m.plan, 1, &len, nullptr, 1, len, nullptr, 1, static_cast<int>(m.bins),
                          CUFFT_R2C, static_cast<int>(transforms)),
            "cufftPlanMany");
  m.has_plan = true;
  check(cudaMemset(m.in.get(), 0, m.in.size() * sizeof(float)), "cudaMemset");  // no stale inputs
}

WelchBatch::~WelchBatch() = default;
std::int64_t WelchBatch::segments() const noexcept { return impl_->segments; }
std::int64_t WelchBatch::bins() const noexcept { return impl_->bins; }
std::int64_t WelchBatch::batch_records() const noexcept { return impl_->batch; }

void WelchBatch::enqueue(const float* x, std::int64_t ld, std::int64_t columns, double* bins_out,
                         Stream s) const {
  const Impl& m = *impl_;
  const auto st = static_cast<cudaStream_t>(s);
  check_fft(cufftSetStream(m.plan, st), "cufftSetStream");
  for (std::int64_t c0 = 0; c0 < columns; c0 += m.batch) {
    const std::int64_t w = std::min(m.batch, columns - c0);
    const std::int64_t elements = w * m.segments * m.segment;
    welch_gather_kernel<<<blocks_for(elements, 256), 256, 0, st>>>(x + c0, ld, w, m.window.get(),
                                                                    m.segment, m.segments, m.in.get());
    check_launch("welch_gather_kernel");
    // The whole batch is transformed (a partial last batch transforms the previous inputs of the
    // unused transforms: computed and never read).
    check_fft(cufftExecR2C(m.plan, m.in.get(), reinterpret_cast<cufftComplex*>(m.spectra.get())),
              "cufftExecR2C");
    welch_bins_kernel<<<blocks_for(w * m.bins, 256), 256, 0, st>>>(m.spectra.get(), w, m.segments,
                                                                    m.bins, bins_out + c0 * m.bins);
    check_launch("welch_bins_kernel");
  }
}

}  // namespace gustmc::kernels::cuda
