// The in-situ analysis on the CUDA device: for every channel of an EnsembleAnalysis (the gust
// components, then the outputs of the loads model) the RecordStatistics that
// ComponentStatistics::compute_records gives on the CPU, computed where the histories are
// (record_statistics_body, acov_body, welch_segments_body + cuFFT, lti_body), so that only the
// records cross PCIe. No CUDA types here; built (and refusing with a clear error) without CUDA.
//
// Agreement with the CPU records of the same realizations (tests/test_gpu_backend.cpp; the bodies
// on the CPU scalar path: tests/test_cuda_statistics_bodies.cpp):
//   s1..s4, max, min, crossing counts, autocovariance    identical bits
//   loads response (hence all its statistics but the PSD)   identical bits (no FMA contraction)
//   Welch bins (cuFFT vs FFTW, both float)   |b - b'| <= 2 eps sqrt(E) (sqrt b + sqrt b') per bin,
//                                            eps = welch_float_fft_error(N) (4.0e-6 at N = 1024)
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "gustmc/component_statistics.hpp"
#include "gustmc/ensemble_analysis.hpp"
#include "gustmc/hdf5_output.hpp"
#include "gustmc/kernels/record_statistics_body.hpp"
#include "gustmc/loads_model.hpp"
#include "gustmc/run_config.hpp"

namespace gustmc {

class CudaGenerator;

namespace cuda_detail {
/// How many leading columns of a chunk get the limited statistics (psd_realizations,
/// acov_realizations: only realizations with run index < limit; 0 = all), the chunk's column 0
/// being realization `index` of the run and `width` its columns (compute_records' rule per record).
std::int64_t limited_columns(std::int64_t limit, std::int64_t index, std::int64_t width);
/// The host half of the device analysis: records [0, count) of one channel from what comes back
/// over PCIe, in the layouts the device writes them (record-major, so that each record's values
/// are one contiguous run): partials[i] (record_statistics_body), bins[i * n_bins + k] for records
/// i < psd_cols (Welch bin sums, `segments` per record), lagged[i * lags + l] for records
/// i < acov_cols (lagged-product sums, divided here by n_used - l as compute_records does).
/// Records past psd_cols / acov_cols get empty bins / acov.
void assemble_records(const kernels::RecordPartials* partials, int n_levels, const double* bins,
                      std::int64_t n_bins, std::int64_t psd_cols, std::int64_t segments,
                      const double* lagged, std::int64_t lags, std::int64_t acov_cols,
                      std::int64_t n_used, std::int64_t count, RecordStatistics* out);
}  // namespace cuda_detail

/// A plan: device buffers, levels, cuFFT plans and the loads matrices are set up once from the
/// channels; run() then streams chunks of realizations through the generator's device kernels and
/// the statistics bodies, and hands each chunk's records to the sink in realization order.
class CudaAnalysis {
 public:
  /// records[ch][i]: channel ch's record of realization first_index + i of the run, i < count.
  using RecordsSink = std::function<void(std::int64_t first_index, std::int64_t count,
                                         const std::vector<const RecordStatistics*>& records)>;
  /// `channels`: what each record must hold (their options(): levels <= 32, welch_segment,
  /// max_lag, skip_samples, psd/acov_realizations), one per gust component of `generator` (matched
  /// by name) and then one per output of `loads` (<= 32 states, 16 outputs). Throws
  /// Error(invalid_input) for what the device bodies cannot hold, Error(backend) without CUDA.
  CudaAnalysis(const CudaGenerator& generator, const std::vector<ComponentStatistics>& channels,
               const std::optional<LoadsModel>& loads);
  ~CudaAnalysis();
  CudaAnalysis(const CudaAnalysis&) = delete;
  CudaAnalysis& operator=(const CudaAnalysis&) = delete;

  /// Realizations first_realization ... + count of the ensemble, which are realizations
  /// first_index ... of the run (psd_realizations / acov_realizations count from the run's start).
  /// `cancel`: checked after every chunk (throws Error(io, "interrupted")).
  void run(std::uint64_t seed, std::uint64_t first_realization, std::int64_t first_index,
           std::int64_t count, const RecordsSink& sink, const std::atomic<bool>* cancel = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// run_with_analysis hands the job to write_with_device_analysis when the generator is the CUDA
/// backend, analysis.enabled and output.store = statistics.
bool device_analysis_applies(const RunConfig& config, const EnsembleGenerator& generator);

/// `gustmc run` with output.store = statistics on the CUDA backend: the first
/// max(output.keep_histories, 1) realizations through write_ensemble_hdf5 as on the CPU (their
/// histories come to the host through generate() anyway: stored, loads histories written, analysed
/// by `analysis` on the host), the rest on the device (CudaAnalysis) merged into `analysis` in
/// order before extras.before_commit writes /analysis. The file's run_realizations and the
/// components' sigma_hat / mean_hat then cover the whole run, as on the CPU.
EnsembleWriteSummary write_with_device_analysis(const RunConfig& config,
                                                const EnsembleGenerator& generator,
                                                EnsembleAnalysis& analysis,
                                                const std::atomic<bool>* cancel,
                                                std::function<void(std::int64_t, std::int64_t)> progress,
                                                const EnsembleWriteExtras& extras);

}  // namespace gustmc
