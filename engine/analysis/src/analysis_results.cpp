// EnsembleAnalysis::results(): per channel the estimates beside their predictions (moments, Welch
// PSD against its expectation, autocovariance, level crossings against Rice, the sampled-Gaussian
// rate and, for a sum of sinusoids, its own rate), then the PSD method of CS-25.341(b) beside
// Monte Carlo for every loads output.
#include <cstdio>
#include <exception>

#include "analysis_math.hpp"
#include "gustmc/ensemble_analysis.hpp"
#include "gustmc/psd_loads.hpp"
#include "gustmc/spectrum.hpp"

namespace gustmc {
namespace {

using namespace analysis_detail;

void moments_result(const ComponentStatistics& s, ChannelResult& r) {
  r.sigma_hat = s.sigma_hat();
  r.mean_hat = s.mean();
  r.skewness = s.skewness();
  r.kurtosis = s.kurtosis();
  r.realization_sigma = s.realization_sigma();
  // 95 % interval of sigma from the spread of the per-realization mean squares
  const double R = double(r.realization_sigma.size());
  double mean = 0, m2 = 0;
  for (double x : r.realization_sigma) mean += x * x;
  mean /= R;
  for (double x : r.realization_sigma) m2 += (x * x - mean) * (x * x - mean);
  const double se = R > 1 ? std::sqrt(m2 / (R - 1) / R) : NAN;
  r.sigma_ci_lo = std::sqrt(std::max(0.0, mean - kZ95 * se));
  r.sigma_ci_hi = std::sqrt(mean + kZ95 * se);
}

/// The Welch estimate against psd_target and, for Gaussian records, against its own expectation
/// with the 99 % chi-square band. `lines`: a fixed-frequency sum of sinusoids (no band: its bins
/// are sums of a few lines, the same in every segment).
void psd_result(const ChannelModel& m, const ComponentStatistics& s, double dx, bool lines,
                ChannelResult& r) {
  if (s.psd().segments() == 0) return;
  r.omega = s.psd().omega();
  r.psd_hat = s.psd().psd();
  std::size_t inside = 0, tested = 0;
  // The expectation of the Welch estimate itself (Phi_s seen through the Hann window), from
  // the autocovariance: E|X_k|^2 = sum_{|m| < N} c_w[m] R(m Dx) cos(2 pi k m / N), c_w the
  // window's autocorrelation; it differs from Phi_s where Phi_s changes within a few bins.
  const std::size_t N = s.psd().segment_length();
  const bool expect = m.autocorrelation && !lines;
  std::vector<double> cw, Rm, cos_table;
  double wpow = 0;
  if (expect) {
    cos_table.resize(N);  // cos(2 pi j / N): the sums below take k m mod N
    for (std::size_t j = 0; j < N; ++j) cos_table[j] = std::cos(2.0 * kPi * double(j) / double(N));
    std::vector<double> w(N);
    for (std::size_t j = 0; j < N; ++j) {
      w[j] = 0.5 * (1.0 - std::cos(2.0 * kPi * double(j) / double(N)));
      wpow += w[j] * w[j];
    }
    cw.assign(N, 0.0);
    Rm.resize(N);
    for (std::size_t mm = 0; mm < N; ++mm) {
      for (std::size_t j = 0; j + mm < N; ++j) cw[mm] += w[j] * w[j + mm];
      Rm[mm] = m.autocorrelation(double(mm) * dx);
    }
  }
  for (std::size_t k = 0; k < r.omega.size(); ++k) {
    r.psd_dof.push_back(s.psd().dof(k));
    r.psd_target.push_back(m.psd ? m.psd(r.omega[k]) : NAN);
    double e = NAN;
    if (expect) {
      double sum = cw[0] * Rm[0];
      for (std::size_t mm = 1; mm < N; ++mm) sum += 2.0 * cw[mm] * Rm[mm] * cos_table[k * mm % N];
      const bool edge = k == 0 || k + 1 == r.omega.size();
      e = (edge ? 1.0 : 2.0) * dx / (2.0 * kPi * wpow) * sum;
    }
    r.psd_expected.push_back(e);
    if (k == 0 || k + 1 == r.omega.size() || !expect) continue;
    boost::math::chi_squared chi(r.psd_dof.back());
    const double ratio = r.psd_hat[k] / e;
    ++tested;
    inside += ratio >= boost::math::quantile(chi, 0.005) / r.psd_dof.back() &&
              ratio <= boost::math::quantile(chi, 0.995) / r.psd_dof.back();
  }
  r.psd_bins_inside_99 = tested && !lines ? double(inside) / double(tested) : NAN;
}

void autocovariance_result(const ChannelModel& m, const ComponentStatistics& s, double dx,
                           ChannelResult& r) {
  r.acov_hat = s.autocovariance();
  for (std::size_t l = 0; l < r.acov_hat.size(); ++l) {
    r.lag_ft.push_back(double(l) * dx);
    r.acov_target.push_back(m.autocorrelation ? m.autocorrelation(double(l) * dx) : NAN);
  }
}

/// Level k of a K-term sum of sinusoids: its own crossing rate N(y) = p(y) E|y'| / 2, scaled to
/// the sampled record like rate_discrete (y and y' taken as independent).
void sos_crossing_rate(const ChannelModel& m, std::size_t k, double y, double sig, ChannelResult& r) {
  if (k == 0) {  // against a Gaussian derivative of the same variance, sum A^2 Omega_k^2 / 2
    // (the segment centroids: exact for fixed frequencies, the segments' mean for randomized)
    double m2_lines = 0;
    for (double w : m.sos_omega) m2_lines += 0.5 * m.sos_amplitude * m.sos_amplitude * w * w;
    const double gauss = std::sqrt(m2_lines) * std::sqrt(2.0 / kPi);
    r.sos_derivative_ratio = sos_abs_derivative(m.sos_amplitude, m.sos_omega) / gauss;
  }
  const double h = y / sig;
  const double p_sos = sos_density(y, m.sos_amplitude, m.sos_terms);
  const double p_gauss = std::exp(-0.5 * h * h) / (std::sqrt(2.0 * kPi) * sig);
  const double ratio = p_sos / p_gauss * r.sos_derivative_ratio;
  r.rate_sos_per_ft.push_back(r.rate_discrete_per_ft.back() * ratio);
  r.sos_rate_error.push_back(ratio - 1.0);
}

/// Counted crossing rates with their 95 % intervals, Rice and the sampled-Gaussian rate (Owen's
/// T), record maxima against the Poisson law, and for a sum of sinusoids its own rate.
void crossings_result(const ChannelModel& m, const ComponentStatistics& s, double dx,
                      double flight_length_ft, ChannelResult& r) {
  const LevelCrossingCounter& cr = s.crossings();
  r.levels = cr.levels();
  r.up = cr.up();
  r.down = cr.down();
  r.intervals = cr.intervals();
  r.record_max = cr.record_max();
  r.record_min = cr.record_min();
  const double X = double(r.intervals) * dx;  // ft of path observed
  const double n_rec = double(r.record_max.size());
  const double record_ft = n_rec > 0 ? X / n_rec : 0;
  const double n0_rice = m.n0_rice_per_ft();
  const double sig = m.sigma_expected;
  const bool sos = m.sos_terms > 0 && m.sos_amplitude > 0 && !m.sos_omega.empty();
  for (std::size_t k = 0; k < r.levels.size(); ++k) {
    const double y = r.levels[k];
    r.rate_up_per_ft.push_back(double(r.up[k]) / X);
    r.rate_down_per_ft.push_back(double(r.down[k]) / X);
    // Counts of independent records: the total's variance is R times the between-record
    // variance (with Garwood's Poisson interval as the floor for rare crossings, where a few
    // records hold all of them).
    const double c = double(r.up[k]), c2 = cr.up_squares()[k];
    const double se = n_rec > 1 ? std::sqrt(std::max(0.0, n_rec / (n_rec - 1) * (c2 - c * c / n_rec))) : NAN;
    r.up_count_se.push_back(se);
    const double cd = double(r.down[k]), cd2 = cr.down_squares()[k];
    r.down_count_se.push_back(
        n_rec > 1 ? std::sqrt(std::max(0.0, n_rec / (n_rec - 1) * (cd2 - cd * cd / n_rec))) : NAN);
    const auto [plo, phi] = poisson_ci(r.up[k]);
    r.rate_ci_lo_per_ft.push_back(std::max(0.0, std::min(plo, c - kZ95 * se)) / X);
    r.rate_ci_hi_per_ft.push_back(std::max(phi, c + kZ95 * se) / X);
    r.rate_rice_per_ft.push_back(n0_rice * std::exp(-0.5 * y * y / (sig * sig)));
    const double p_int = sampled_upcrossing_probability(y, sig, m.rho1);
    r.rate_discrete_per_ft.push_back(p_int / dx);
    std::int64_t exceeded = 0;
    for (double mx : r.record_max) exceeded += mx >= y;
    r.p_exceed_hat.push_back(n_rec > 0 ? double(exceeded) / n_rec : NAN);
    r.p_exceed_pred.push_back(1.0 - std::exp(-p_int / dx * record_ft));
    r.p_exceed_flight.push_back(1.0 - std::exp(-p_int / dx * flight_length_ft));
    if (sos) sos_crossing_rate(m, k, y, sig, r);
  }
}

/// The warning where the Gaussian rates depart from a K-term SoS's own by more than 10 %.
void sos_tail_warning(const ChannelModel& m, ChannelResult& r) {
  if (r.sos_rate_error.empty()) return;
  const double sig = m.sigma_expected;
  const double bound = m.sos_amplitude * m.sos_terms;
  double first_bad = NAN, worst = 0;
  for (std::size_t k = 0; k < r.levels.size(); ++k) {
    if (std::isfinite(first_bad)) break;
    if (std::fabs(r.sos_rate_error[k]) > 0.1 || r.levels[k] >= bound) {
      first_bad = r.levels[k] / sig;
      worst = r.sos_rate_error[k];
    }
  }
  if (!std::isfinite(first_bad)) return;
  char buf[500];
  std::snprintf(buf, sizeof buf,
                "%s: from %.3g sigma up, Gaussian crossing rates are off by more than 10 %% "
                "for a %d-term SoS (%+.0f %% at %.3g sigma: marginal kurtosis 3 - 3/(2K) = "
                "%.4f, derivative E|y'| = %.3f x Gaussian; no value exceeds A K = %.3g "
                "sigma): use more terms (generator.terms) or a filter method (dryden-exact) "
                "for these levels",
                m.name.c_str(), first_bad, m.sos_terms, 100 * worst, first_bad,
                3.0 - 1.5 / m.sos_terms, r.sos_derivative_ratio, bound / sig);
  r.warnings.push_back(buf);
}

/// The PSD method's integrals of every loads output at once (each a few hundred thousand |H|^2 Phi
/// evaluations; the cores are idle after the run).
std::vector<PsdResponse> psd_method(const LoadsModel& loads, const TurbulenceParameters& turbulence,
                                    const std::vector<const ChannelResult*>& load_channels) {
  const ContinuousStateSpace& sys = loads.system;
  const double V = loads.airspeed_fps;
  std::vector<GustInput> gusts;
  for (std::size_t j = 0; j < loads.inputs.size(); ++j)
    gusts.push_back({int(j), ComponentSpectrum::make(loads.inputs[j], turbulence)});
  std::vector<PsdResponse> psd(load_channels.size());
  std::exception_ptr failure;
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t k = 0; k < load_channels.size(); ++k) {
    try {
      const ChannelResult& ch = *load_channels[k];
      int out = 0;
      while (sys.output_names[std::size_t(out)] != ch.model.name) ++out;
      psd[k] = psd_response(sys, out, gusts, V, ch.model.band_rad_per_ft * V, turbulence.sigma_w_fps);
    } catch (...) {
#pragma omp critical(gustmc_psd_response)
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
  return psd;
}

/// One output's PSD-method quantities (CS-25.341(b)) beside the Monte-Carlo ones.
LoadComparison compare_load(const LoadsModel& loads, double sigma_w, const ChannelResult& ch,
                            const PsdResponse& p) {
  const double V = loads.airspeed_fps;
  const double rate = loads.design_rate_per_hour;
  LoadComparison lc;
  lc.output = ch.model.name;
  lc.unit = ch.model.unit;
  lc.psd_sigma = p.sigma_y;
  lc.psd_a_bar = p.a_bar;
  lc.psd_n0_per_s = p.n0_per_s;
  lc.psd_omega_max_rad_s = p.omega_max_rad_s;
  lc.psd_n0_sampled_per_s = std::acos(ch.model.rho1) / (2.0 * kPi * loads.dt_s);
  lc.psd_limit_increment = loads.u_sigma_fps * p.a_bar;
  lc.psd_design_level = rice_level(p.n0_per_s * 3600.0, p.sigma_y, rate);
  lc.mc_sigma = ch.sigma_hat;
  lc.mc_sigma_lo = ch.sigma_ci_lo;
  lc.mc_sigma_hi = ch.sigma_ci_hi;
  lc.mc_a_bar = ch.sigma_hat / sigma_w;
  lc.mc_a_bar_lo = ch.sigma_ci_lo / sigma_w;
  lc.mc_a_bar_hi = ch.sigma_ci_hi / sigma_w;
  lc.mc_limit_increment = loads.u_sigma_fps * lc.mc_a_bar;
  lc.mc_limit_lo = loads.u_sigma_fps * lc.mc_a_bar_lo;
  lc.mc_limit_hi = loads.u_sigma_fps * lc.mc_a_bar_hi;
  // N0 counted: up-crossings of zero (levels always include 0).
  const std::size_t z = std::size_t(std::find(ch.levels.begin(), ch.levels.end(), 0.0) - ch.levels.begin());
  if (z < ch.levels.size()) {
    lc.mc_n0_per_s = ch.rate_up_per_ft[z] * V;
    lc.mc_n0_lo = ch.rate_ci_lo_per_ft[z] * V;
    lc.mc_n0_hi = ch.rate_ci_hi_per_ft[z] * V;
    auto level = [&](double n0, double sigma) {
      return n0 * 3600.0 > rate ? rice_level(n0 * 3600.0, sigma, rate) : NAN;
    };
    lc.mc_design_level = level(lc.mc_n0_per_s, lc.mc_sigma);
    lc.mc_design_lo = level(lc.mc_n0_lo, lc.mc_sigma_lo);
    lc.mc_design_hi = level(lc.mc_n0_hi, lc.mc_sigma_hi);
  }
  return lc;
}

}  // namespace

AnalysisResults EnsembleAnalysis::results() const {
  AnalysisResults res;
  const double dx = ensemble_.grid.dx_ft;
  res.realizations = realizations_;
  res.samples = ensemble_.grid.samples;
  res.dx_ft = dx;
  res.airspeed_fps = ensemble_.turbulence.airspeed_fps;
  res.method = ensemble_.method;
  res.loads_model = loads_;
  res.flight_length_ft = settings_.flight_length_ft > 0 ? settings_.flight_length_ft
                                                        : dx * double(ensemble_.grid.samples - 1);
  // The chi-square band holds for Gaussian records (the filter methods and their loads). An SoS
  // record is K lines, the same in every segment: its bins are sums of a few lines (Poisson-like
  // counts of lines per bin with randomized frequencies), so no band is tested.
  const bool lines = is_sum_of_sinusoids(ensemble_.method);
  for (std::size_t i = 0; i < models_.size(); ++i) {
    const ChannelModel& m = models_[i];
    const ComponentStatistics& s = stats_[i];
    ChannelResult r;
    r.model = m;
    if (s.realizations() > 0) {
      moments_result(s, r);
      psd_result(m, s, dx, lines, r);
      autocovariance_result(m, s, dx, r);
      crossings_result(m, s, dx, res.flight_length_ft, r);
      sos_tail_warning(m, r);
      if (!m.spec_departure.empty()) r.warnings.push_back(m.spec_departure);
    }
    res.channels.push_back(std::move(r));
  }
  if (loads_) {
    std::vector<const ChannelResult*> load_channels;
    for (const ChannelResult& ch : res.channels)
      if (ch.model.is_load) load_channels.push_back(&ch);
    const std::vector<PsdResponse> psd = psd_method(*loads_, ensemble_.turbulence, load_channels);
    for (std::size_t k = 0; k < load_channels.size(); ++k)
      res.loads.push_back(compare_load(*loads_, ensemble_.turbulence.sigma_w_fps, *load_channels[k], psd[k]));
  }
  return res;
}

}  // namespace gustmc
