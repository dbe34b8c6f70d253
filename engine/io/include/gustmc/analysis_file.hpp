// The /analysis group of a gustmc file (format "gustmc-analysis", version 1, docs/file-format.md)
// and the /loads response histories beside the gusts.
//
// Layout:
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
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "gustmc/analysis_results.hpp"
#include "gustmc/ensemble_analysis.hpp"
#include "gustmc/ensemble_file.hpp"
#include "gustmc/loads_model.hpp"

namespace gustmc {

inline constexpr const char* analysis_format_name = "gustmc-analysis";
inline constexpr std::int64_t analysis_format_version = 1;

/// Writes `results` as /analysis (replacing an existing group) into the open HDF5 file `file_id`
/// (an hid_t). `source` says how it was made ("in-situ (gustmc run)", "gustmc analyze").
void write_analysis_group(std::int64_t file_id, const AnalysisResults& results,
                          const std::string& source);

/// /loads/<output> datasets of an open ensemble file, float32 [realization][sample], chunked along
/// realizations, attributes units and skip_samples; written block by block on the writer thread
/// (after the gust histories of the same block).
class LoadsHistoryWriter {
 public:
  /// `rows` realizations of `samples` samples in `file_id` (Hdf5EnsembleWriter::file_id()).
  LoadsHistoryWriter(std::int64_t file_id, const LoadsModel& model, std::int64_t rows,
                     std::int64_t samples, std::int64_t chunk_rows);
  ~LoadsHistoryWriter();
  LoadsHistoryWriter(const LoadsHistoryWriter&) = delete;
  LoadsHistoryWriter& operator=(const LoadsHistoryWriter&) = delete;
  /// Rows [row, row + count) (clipped to the datasets) of every output, outputs[i] in the SoA
  /// layout [sample][ld].
  void write(std::int64_t row, std::int64_t count, const std::vector<float*>& outputs, std::int64_t ld);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Where write_analysis_file puts the new /analysis.
struct AnalysisTarget {
  std::string output;     ///< the file written: a copy of the input with the new /analysis
  bool in_place = false;  ///< replace the input itself (output ignored)
  bool force = false;     ///< replace an existing regular file `output`
};

/// The checks write_analysis_file makes of its target before anything is written (the output is
/// not the input, nothing or a regular file is there, an existing one only with force), to be
/// made before a long analysis. Throws Error(io, ...).
void check_analysis_target(const std::string& input, const AnalysisTarget& target);

/// Writes a copy of the ensemble file `input` whose /analysis is `results` (an existing one
/// replaced) and whose root attributes `root` replace those of the same names; every name in
/// `remove_root` that `root` does not set is removed. The copy is made under a temporary name
/// beside the target, fsynced and renamed onto it: the target holds the old file or the new one,
/// never a partial one, and `input` is never modified unless `target.in_place`. Throws
/// Error(io | hdf5, ...).
void write_analysis_file(const std::string& input, const AnalysisTarget& target,
                         const AnalysisResults& results, const std::string& source,
                         const std::vector<Attribute>& root = {},
                         const std::vector<std::string>& remove_root = {});

}  // namespace gustmc
