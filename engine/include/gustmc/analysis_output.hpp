// The /analysis group of a gustmc file (format "gustmc-analysis", version 1), and `gustmc analyze`:
// the same analysis as in-situ reduction, streamed from a stored gustmc-ensemble file.
//
// Layout (documented in the README):
//   /loads/<output>           float32 [realization][sample]: the loads model's response histories
//                             (attrs units, skip_samples), when loads.store_histories
//   /analysis                 attrs: format, format_version, source, realizations, samples, dx_ft,
//                                    airspeed_fps, method, flight_length_ft
//   /analysis/<u|v|w|p|q|r>   one group per gust component, and
//   /analysis/loads/<output>  one per output of the loads model (the group /analysis/loads holds
//                             the model's attributes: description, A, B, C, D, dt_s, U_sigma ...)
//     attrs:    unit, sigma_hat, sigma_ci_lo, sigma_ci_hi (95 %), sigma_generated, sigma_spec,
//               mean_hat, skewness, kurtosis, band_rad_per_ft, n0_rice_per_ft, n0_rice_per_s,
//               rho1, skip_samples, psd_bins_inside_99, [sos_terms, sos_amplitude,
//               sos_tail_bound, sos_kurtosis, sos_derivative_ratio], warnings; loads outputs also
//               psd_* and mc_* (the PSD method beside Monte Carlo, with *_lo/*_hi 95 % bounds)
//     datasets: realization_sigma [R]; omega_rad_per_ft, psd_hat, psd_target (the sampled
//               sequence's spectrum), psd_expected (the Welch estimate's expectation), psd_dof
//               [bins]; lag_ft, acov_hat, acov_target [lags]; level, up, down, rate_up_per_ft,
//               rate_down_per_ft, rate_up_per_s, rate_down_per_s, rate_ci_lo_per_ft, rate_ci_hi_per_ft (95 %, from the
//               between-record variance of the counts), up_count_se, down_count_se,
//               rate_rice_per_ft, rate_discrete_per_ft, p_exceed_hat, p_exceed_pred, p_exceed_flight,
//               [sos_rate_error, rate_sos_per_ft] [levels]; record_max, record_min [R]
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "gustmc/ensemble_analysis.hpp"
#include "gustmc/hdf5_output.hpp"
#include "gustmc/run_config.hpp"

namespace gustmc {

inline constexpr const char* analysis_format_name = "gustmc-analysis";

/// Writes `results` as /analysis (replacing an existing group) into the open HDF5 file `file_id`
/// (an hid_t). `source` says how it was made ("in-situ (gustmc run)", "gustmc analyze").
void write_analysis_group(std::int64_t file_id, const AnalysisResults& results,
                          const std::string& source);

/// What `gustmc run` did: the file written and, with analysis.enabled, the in-situ analysis.
struct RunSummary {
  EnsembleWriteSummary write;
  std::optional<AnalysisResults> analysis;
};

/// The whole `gustmc run` job: the ensemble streamed to `config.output.path` (every realization,
/// or with output.store = statistics only the first output.keep_histories), the loads model's
/// response histories as /loads/<output> [realization][sample] (loads.store_histories), and the
/// in-situ analysis written as /analysis before the file is committed under its final name.
RunSummary run_with_analysis(const RunConfig& config, const EnsembleGenerator& generator,
                             const std::atomic<bool>* cancel = nullptr,
                             std::function<void(std::int64_t, std::int64_t)> progress = {});

struct FileAnalysis {
  RunConfig config;          ///< reconstructed from the file's attributes (+ overrides)
  AnalysisResults results;
};

/// Reads the gustmc-ensemble file `path` in blocks of `block_realizations` (0: ~32 MiB), runs the
/// analysis of ensemble_analysis.hpp with the file's own configuration (analysis.* keys may be
/// overridden by `overrides`, "key=value"), then writes /analysis into the file and flushes it.
/// Throws Error(io | hdf5 | invalid_input) naming the file or key at fault.
FileAnalysis analyze_ensemble_file(const std::string& path, const std::vector<std::string>& overrides,
                                   std::int64_t block_realizations = 0,
                                   const std::function<void(std::int64_t, std::int64_t)>& progress = {});

}  // namespace gustmc
