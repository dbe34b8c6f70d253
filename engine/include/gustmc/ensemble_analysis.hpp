// The exceedance and loads analysis of an ensemble, fed block by block in the SoA layout (during
// generation, as a BlockSink, or from a stored file by `gustmc analyze`): per channel (gust
// components and the outputs of the loads model) the statistics of component_statistics.hpp,
// compared with what the spectrum predicts:
//   - sigma-hat against the spec sigma (MIL-F-8785C) and the generator's own variance (SoS: the
//     retained power), skewness, kurtosis (Gaussian 3; a K-term SoS has 3 - 3/(2K));
//   - the Welch PSD against Phi, the autocovariance against R(xi);
//   - level crossings N(y) against Rice (1944), N(y) = N0 exp(-y^2 / 2 sigma^2) with
//     N0 = (1/2 pi) (m2/m0)^(1/2) over the band the record holds (the velocity spectra have an
//     infinite m2: the band is stated), and against the exact rate of a sampled Gaussian sequence,
//     P(x_k < y <= x_{k+1}) = 2 T(y/sigma, ((1 - rho1)/(1 + rho1))^(1/2)) (Owen's T; rho1 the
//     correlation of neighbouring samples), which tends to Rice as Dx -> 0;
//   - record maxima against the Poisson (Rice/Gumbel) law P(max < y) = exp(-N(y) X);
//   - for the loads model, the PSD method of CS-25.341(b) (sigma_y, A-bar, N0, limit load
//     1 g +/- U_sigma A-bar, the load exceeded at a given rate) beside the same quantities counted
//     from the Monte-Carlo response, with 95 % confidence intervals.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "gustmc/component_statistics.hpp"
#include "gustmc/ensemble.hpp"
#include "gustmc/generator.hpp"
#include "gustmc/loads_model.hpp"
#include "gustmc/run_config.hpp"

namespace gustmc {

inline constexpr std::int64_t analysis_format_version = 1;

/// What one channel is compared with. Spatial throughout (Omega rad/ft, xi ft); rates per second
/// follow with V.
struct ChannelModel {
  std::string name, unit;
  bool is_load = false;
  double sigma_spec = 0;       ///< sqrt of the spec spectrum's variance (whole band)
  double sigma_expected = 0;   ///< what the generator is built to produce (SoS: retained power)
  std::function<double(double)> psd;              ///< one-sided target Phi(Omega)
  std::function<double(double)> autocorrelation;  ///< R(xi); empty when there is no closed form
  double band_rad_per_ft = 0;  ///< Rice's band: the SoS band edge, else the Nyquist pi/Dx
  double m0_band = 0, m2_band = 0;  ///< int_0^band Omega^k Phi, k = 0, 2
  double rho1 = 0;             ///< correlation of neighbouring samples of the generated process
  int sos_terms = 0;           ///< K (0: not a sum of sinusoids)
  double sos_amplitude = 0;    ///< A of each term
  std::vector<double> sos_omega;  ///< the term frequencies (segment centroids) [rad/ft]
  std::int64_t skip_samples = 0;
  double n0_rice_per_ft() const;  ///< (1/2 pi) sqrt(m2_band / m0_band)
};

struct ChannelResult {
  ChannelModel model;
  double sigma_hat = 0, mean_hat = 0, skewness = 0, kurtosis = 0;
  double sigma_ci_lo = 0, sigma_ci_hi = 0;  ///< 95 %, from the spread of per-realization sigma
  std::vector<double> realization_sigma;
  /// psd_target: the spectrum of the sampled sequence; psd_expected: the expectation of the
  /// Welch estimate (psd_target seen through the Hann window), the centre of its chi-square band.
  std::vector<double> omega, psd_hat, psd_target, psd_expected, psd_dof;
  double psd_bins_inside_99 = 0;  ///< bins 1 ... N/2-1 inside the 99 % chi-square band of psd_expected
  std::vector<double> lag_ft, acov_hat, acov_target;
  std::vector<double> levels;     ///< y [unit]
  std::vector<std::int64_t> up, down;
  std::int64_t intervals = 0;     ///< sum over records of (samples - 1)
  /// Rates and their 95 % interval from the between-record variance of the counts.
  std::vector<double> rate_up_per_ft, rate_down_per_ft, rate_ci_lo_per_ft, rate_ci_hi_per_ft;
  std::vector<double> up_count_se, down_count_se;  ///< standard errors of the total counts
  std::vector<double> rate_rice_per_ft, rate_discrete_per_ft;
  /// For a K-term SoS: its own crossing rate, N(y) = p(y) E|y'| / 2 with the density p of a sum
  /// of K random-phase sines and E|y'| of its derivative (both from the characteristic function
  /// prod_k J0(A Omega_k t); y and y' taken as independent), scaled to the sampled record like
  /// rate_discrete; and the relative error of the Gaussian prediction, rate_sos / rate_discrete - 1.
  std::vector<double> rate_sos_per_ft, sos_rate_error;
  double sos_derivative_ratio = NAN;  ///< E|y'| of the SoS / E|y'| of a Gaussian of the same m2
  std::vector<double> record_max, record_min;
  std::vector<double> p_exceed_hat, p_exceed_pred;  ///< P(max over a record >= y)
  std::vector<double> p_exceed_flight;              ///< predicted for analysis.flight_length_ft
  std::vector<std::string> warnings;
};

/// The PSD method beside Monte Carlo for one output of the loads model.
struct LoadComparison {
  std::string output, unit;
  double psd_sigma = 0, psd_a_bar = 0, psd_n0_per_s = 0, psd_omega_max_rad_s = 0;
  /// The zero up-crossing rate a record sampled at dt shows for the PSD method's spectrum (the
  /// sampled-Gaussian rate arccos(rho1) / (2 pi dt)): what the Monte-Carlo count estimates.
  double psd_n0_sampled_per_s = 0;
  double psd_limit_increment = 0;  ///< U_sigma A-bar
  double psd_design_level = 0;     ///< Rice level at design_rate_per_hour
  double mc_sigma = 0, mc_sigma_lo = 0, mc_sigma_hi = 0;
  double mc_a_bar = 0, mc_a_bar_lo = 0, mc_a_bar_hi = 0;
  double mc_n0_per_s = 0, mc_n0_lo = 0, mc_n0_hi = 0;
  double mc_limit_increment = 0, mc_limit_lo = 0, mc_limit_hi = 0;
  double mc_design_level = 0, mc_design_lo = 0, mc_design_hi = 0;
};

struct AnalysisResults {
  std::int64_t realizations = 0, samples = 0;
  double dx_ft = 0, airspeed_fps = 0, flight_length_ft = 0;
  std::string method;
  std::vector<ChannelResult> channels;
  std::vector<LoadComparison> loads;
  std::optional<LoadsModel> loads_model;
};

/// The channel models of a run: one per gust component, then one per loads output.
/// `generator_attributes` are the generator's attributes (SoS terms, amplitude, retained power).
std::vector<ChannelModel> channel_models(const RunConfig& config,
                                         const std::vector<Attribute>& generator_attributes,
                                         const std::optional<LoadsModel>& loads);

class EnsembleAnalysis final : public BlockSink {
 public:
  EnsembleAnalysis(const RunConfig& config, const std::vector<Component>& components,
                   const std::vector<Attribute>& generator_attributes,
                   std::optional<LoadsModel> loads);
  ~EnsembleAnalysis() override;

  /// Receives the response histories of each block (output i at outputs[i], SoA, ld of the block)
  /// right after they are computed: the loads histories writer.
  using LoadsHistorySink = std::function<void(std::int64_t row, std::int64_t count,
                                              const std::vector<float*>& outputs, std::int64_t ld)>;
  void set_loads_history_sink(LoadsHistorySink sink) { loads_sink_ = std::move(sink); }

  /// On run_ensemble's generating threads: the statistics (and loads response) of realizations
  /// [begin, end) of the block at `row` while the data are in cache; write_block then only merges
  /// them in order. Without prepare_rows (gustmc analyze), write_block computes everything.
  void prepare_rows(std::int64_t row, std::int64_t begin, std::int64_t end,
                    const BatchView<float>& block) override;
  /// The same from a view of realizations [begin, end) alone (lane i = realization row + begin
  /// + i, any ld; lanes readable up to end - begin rounded up to 16) of a block of at most `rows`
  /// realizations: run_ensemble's per-thread granule buffers, whose contiguous rows make the
  /// statistics pass 2-3x cheaper than the block's.
  void prepare_granule(std::int64_t row, std::int64_t rows, std::int64_t begin, std::int64_t end,
                       const BatchView<float>& granule) override;
  /// The gust statistics of the group's components, computed here while they are in cache;
  /// prepare_granule of the same realizations then does only the rest (the loads response).
  void prepare_components(std::int64_t row, std::int64_t rows, std::int64_t begin,
                          std::int64_t end, const BatchView<float>& granule,
                          const std::vector<Component>& group) override;
  /// Records the statistics take in pieces: none of them gets a Welch periodogram or an
  /// autocovariance (past psd_realizations and acov_realizations), and a loads model has one gust
  /// input (its response runs piece by piece, the state carried) and no /loads histories.
  bool takes_pieces(std::int64_t row, std::int64_t begin, std::int64_t end,
                    std::int64_t n_samples) const override;
  void prepare_piece(std::int64_t row, std::int64_t rows, std::int64_t begin, std::int64_t end,
                     const BatchView<float>& piece, const std::vector<Component>& group,
                     std::int64_t n0, const BatchView<float>* prev) override;
  /// Never reads the block once its realizations were prepared (prepare_rows or prepare_granule).
  bool reads_block() const override { return false; }
  /// The gust components' records hold sum x and sum x^2 over every sample (no skip).
  bool provides_realization_sums(Component c) const override;
  void realization_sums(std::int64_t row, std::int64_t begin, std::int64_t end, Component c,
                        double* sum1, double* sum2) override;
  void write_block(std::int64_t row, std::int64_t count, const BatchView<float>& block) override;
  /// Records computed elsewhere (the CUDA backend's device reduction), merged as write_block
  /// merges its own: records[ch][i] is channel ch's record of realization realizations() + i,
  /// i < count, each of n_samples samples (before the channel's skip_samples). What a record must
  /// hold is in channels()[ch].options() (levels; Welch bins for the first psd_realizations,
  /// autocovariance for the first acov_realizations, empty otherwise).
  void add_records(std::int64_t count, std::int64_t n_samples,
                   const std::vector<const RecordStatistics*>& records);
  /// One per channel: the gust components (in the order given), then the loads outputs.
  const std::vector<ComponentStatistics>& channels() const noexcept { return stats_; }
  std::int64_t realizations() const noexcept { return realizations_; }
  AnalysisResults results() const;
  const std::optional<LoadsModel>& loads() const noexcept { return loads_; }

 private:
  RunConfig config_;
  std::vector<Component> components_;
  std::vector<ChannelModel> models_;
  std::vector<ComponentStatistics> stats_;
  std::optional<LoadsModel> loads_;
  std::vector<float> load_buffer_;
  struct Slot;  // the per-record results of one block in flight (prepare_rows -> write_block)
  Slot& slot_for(std::int64_t row, std::int64_t rows, std::int64_t n_samples);
  /// slot_for, after checking that realizations [begin, end) lie in the block's rows.
  Slot& granule_slot(std::int64_t row, std::int64_t rows, std::int64_t begin, std::int64_t end,
                     std::int64_t n_samples);
  std::mutex slots_mutex_;
  std::vector<std::unique_ptr<Slot>> slots_;
  std::int64_t realizations_ = 0;
  LoadsHistorySink loads_sink_;
};

/// The short table printed at the end of `gustmc run` and by `gustmc analyze`.
std::string format_analysis_table(const AnalysisResults& r);

}  // namespace gustmc
