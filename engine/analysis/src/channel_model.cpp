// The channel models (channel_model.hpp): per gust component the process its generator makes, per
// loads output the discretized model's response to it.
#include "gustmc/channel_model.hpp"

#include <boost/math/quadrature/gauss.hpp>
#include <cmath>
#include <complex>
#include <memory>

#include "analysis_math.hpp"
#include "gustmc/linear_response.hpp"
#include "gustmc/spectrum.hpp"

namespace gustmc {
namespace {

using namespace analysis_detail;

/// R(k), k = 0 ... kmax, of output `row` of `d` driven by unit white noise: C Phi^k P C^T with P
/// the stationary covariance (discrete Lyapunov equation), exact at every lag.
std::vector<double> discrete_autocovariance(const DiscreteSystem& d, int row, long kmax) {
  const int n = d.states();
  const Matrix P = stationary_covariance(d);
  std::vector<double> w(static_cast<std::size_t>(n)), next(w.size());  // Phi^k P C_row^T
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) w[std::size_t(i)] += P(i, j) * d.C(row, j);
  std::vector<double> out(static_cast<std::size_t>(kmax + 1));
  for (long k = 0; k <= kmax; ++k) {
    double r = 0;
    for (int i = 0; i < n; ++i) r += d.C(row, i) * w[std::size_t(i)];
    out[std::size_t(k)] = r;
    for (int i = 0; i < n; ++i) {
      next[std::size_t(i)] = 0;
      for (int j = 0; j < n; ++j) next[std::size_t(i)] += d.Phi(i, j) * w[std::size_t(j)];
    }
    w.swap(next);
  }
  return out;
}

/// The process a forming-filter method makes (its own discrete system, and for a rate by
/// differences rate_scale (y_s - y_{s-n}), Beal Eqs. 45-46), not the spec's: sigma_expected,
/// the sampled spectrum and autocovariance, rho1, and Rice's moments from the continuous filter
/// it realizes. The spec's sigma stays in sigma_spec.
void use_filter_model(const FormingFilterFacts& f, double dx, std::int64_t samples, ChannelModel& m) {
  const long n = f.by_difference ? f.delay_samples : 0;
  const double s2 = f.rate_scale * f.rate_scale;
  // The lags the analysis asks for lie within a record (Welch segments, autocovariance lags).
  const long kmax = static_cast<long>(std::min<std::int64_t>(samples, std::int64_t{1} << 20));
  const std::vector<double> y = discrete_autocovariance(f.discrete, f.row, kmax + n);
  std::vector<double> r(static_cast<std::size_t>(kmax + 1));
  for (long k = 0; k <= kmax; ++k)
    r[std::size_t(k)] = f.by_difference ? s2 * (2 * y[std::size_t(k)] - y[std::size_t(std::labs(k - n))] -
                                                y[std::size_t(k + n)])
                                        : y[std::size_t(k)];
  auto table = std::make_shared<const std::vector<double>>(std::move(r));
  m.autocorrelation = [table, dx, f, n, s2](double xi) {
    const long k = std::lround(std::fabs(xi) / dx);
    if (k < static_cast<long>(table->size())) return (*table)[std::size_t(k)];
    const auto y = [&](long j) { return output_autocovariance(f.discrete, f.row, j); };  // past 2^20 lags
    return f.by_difference ? s2 * (2 * y(k) - y(k - n) - y(k + n)) : y(k);
  };
  m.sigma_expected = std::sqrt((*table)[0]);
  m.rho1 = table->size() > 1 ? (*table)[1] / (*table)[0] : 0.0;
  // |1 - e^{-j Omega n Dx}|^2 = 4 sin^2(Omega n Dx / 2): the difference's gain.
  const double d_ft = static_cast<double>(n) * dx;
  auto gain = [by = f.by_difference, s2, d_ft](double w) {
    if (!by) return 1.0;
    const double h = std::sin(0.5 * w * d_ft);
    return 4.0 * s2 * h * h;
  };
  const int row = f.by_difference ? 0 : f.row;
  m.psd = [d = f.discrete, row, gain](double w) { return gain(w) * output_psd(d, row, w); };
  auto continuous = [c = f.continuous, row, gain](double w) { return gain(w) * continuous_psd(c, row, w); };
  // A rational spectrum (times the difference's gain, a few periods in the band): 16 Gauss-Legendre
  // nodes on each eighth of each decade, from 1e-9 of the band edge.
  auto integrate = [band = m.band_rad_per_ft](const auto& g) {
    using boost::math::quadrature::gauss;
    double sum = 0;
    for (double lo = 0, b = band * 1e-9; lo < band; lo = b, b = std::min(band, b * 10))
      for (int j = 0; j < 8; ++j)
        sum += gauss<double, 16>::integrate(g, lo + (b - lo) * j / 8, lo + (b - lo) * (j + 1) / 8);
    return sum;
  };
  m.m0_band = integrate(continuous);
  m.m2_band = integrate([&](double w) { return w * w * continuous(w); });
}

/// spec_departure of a forming-filter channel `m` (its own process) against the spec `s` sampled
/// at Dx (aliased, folded_psd) with scale L: sigma, the first L Omega where the sampled spectra
/// differ by more than 10 %, their ratio at the band edge, and the lag-1 correlations.
std::string spec_departure(const ChannelModel& m, const ComponentSpectrum& s, Model model, double L_ft,
                           double dx) {
  const auto spec = folded_psd(s, dx, 64);
  const double edge = m.band_rad_per_ft;
  double first_off = NAN;
  const int n = 200;
  for (int i = 0; i <= n && !std::isfinite(first_off); ++i) {
    const double w = edge * std::pow(1e-4, 1.0 - double(i) / n);  // 1e-4 of the edge ... the edge
    const double ratio = m.psd(w) / spec(w);
    if (std::fabs(ratio - 1) > 0.1) first_off = w;
  }
  const double sigma_ratio = m.sigma_expected / m.sigma_spec;
  const bool closed = m.name != "q" && m.name != "r";  // the spec's R(xi) in closed form
  const double rho_spec = closed ? s.autocorrelation(dx) / s.variance() : NAN;
  const bool rho_off = closed && std::fabs(m.rho1 - rho_spec) > 0.02;
  if (std::fabs(sigma_ratio - 1) <= 0.01 && !std::isfinite(first_off) && !rho_off) return {};
  const double top = edge * (1 - 1e-9);
  char buf[600];
  int k = std::snprintf(buf, sizeof buf, "%s: the generated process departs from the spec (%s): "
                        "sigma_gen / sigma_spec = %.3f", m.name.c_str(),
                        std::string(model_name(model)).c_str(), sigma_ratio);
  if (std::isfinite(first_off))
    k += std::snprintf(buf + k, sizeof buf - std::size_t(k),
                       "; the sampled spectrum is off by more than 10 %% from L Omega = %.3g "
                       "(Omega = %.3g rad/ft, L = %g ft) and %.2f x the spec's at the band edge "
                       "L Omega = %.3g",
                       L_ft * first_off, first_off, L_ft, m.psd(top) / spec(top), L_ft * edge);
  if (closed)
    k += std::snprintf(buf + k, sizeof buf - std::size_t(k),
                       "; lag-1 correlation %.3f (spec %.3f)", m.rho1, rho_spec);
  std::snprintf(buf + k, sizeof buf - std::size_t(k), "; the analysis compares with the generated process");
  return buf;
}

/// The model of gust component `c` as `ensemble`'s generator makes it, sampled at Dx.
ChannelModel gust_channel_model(const EnsembleDescription& ensemble, const ComponentDescription& cd,
                                const ComponentSpectrum& s) {
  const double dx = ensemble.grid.dx_ft;
  const double nyquist = kPi / dx;
  const Component c = cd.component;
  ChannelModel m;
  m.name = std::string(component_name(c));
  m.unit = std::string(component_unit(c));
  if (ensemble.method == Method::test_pattern) {  // uniform white samples: no spectrum to compare with
    m.sigma_spec = m.sigma_expected = 1.0 / std::sqrt(12.0);
    m.band_rad_per_ft = nyquist;
    return m;
  }
  m.sigma_spec = std::sqrt(s.variance());
  m.psd = [s](double w) { return s.psd(w); };
  m.sigma_expected = m.sigma_spec;
  m.band_rad_per_ft = nyquist;
  if (cd.filter) {  // a forming filter: the process of its own discrete system
    use_filter_model(*cd.filter, dx, ensemble.grid.samples, m);
    const TurbulenceParameters& tp = ensemble.turbulence;
    const double L = c == Component::u ? tp.L_u_8785c_ft()
                     : c == Component::v || c == Component::r ? tp.L_v_8785c_ft()
                                                              : tp.L_w_8785c_ft();
    m.spec_departure = spec_departure(m, s, tp.model, L, dx);
    return m;
  }
  const bool closed_r = c != Component::q && c != Component::r;
  if (closed_r) m.autocorrelation = [s](double xi) { return s.autocorrelation(xi); };
  const bool lines = cd.sos && cd.sos->fixed_frequencies;  // a line spectrum (Beal Eq. 11)
  if (cd.sos) {
    const SumOfSinusoidsFacts& f = *cd.sos;
    m.sos_terms = f.terms;
    m.sos_amplitude = f.amplitude;
    m.sigma_expected = std::sqrt(f.generated_variance);
    if (std::isfinite(f.band_edge_rad_per_ft)) m.band_rad_per_ft = std::min(f.band_edge_rad_per_ft, nyquist);
    m.sos_omega = f.omega_centroid;
    if (lines && !f.omega_centroid.empty()) {
      // The process a fixed-frequency SoS makes: K lines of power A^2/2 (Beal Eq. 11).
      const double half_a2 = 0.5 * m.sos_amplitude * m.sos_amplitude;
      m.autocorrelation = [centroid = f.omega_centroid, half_a2](double xi) {
        double r = 0;
        for (double w : centroid) r += half_a2 * std::cos(w * xi);
        return r;
      };
    }
  }
  const double band = m.band_rad_per_ft;
  // The spectrum of the sampled sequence, what the Welch estimate converges to: an SoS holds
  // nothing above its band (no aliasing); a filter method samples the continuous process, whose
  // spectrum folds about the Nyquist frequency, Phi_s(Omega) = sum_k Phi(|Omega + 2 pi k / Dx|)
  // (k = -M ... M, the two tails beyond |k| = M by the integral of Phi).
  if (cd.sos)
    m.psd = [s, band](double w) { return w <= band ? s.psd(w) : 0.0; };
  else
    m.psd = folded_psd(s, dx, 256);
  if (!closed_r && !m.autocorrelation) {
    // q and r (MIL-F-8785C's rate spectra) have no closed-form R: the cosine transform of the
    // sampled spectrum by Simpson's rule, 2^13 intervals on [0, band] (>= 16 nodes per period of
    // cos(l Omega Dx) to lag 1024, a Welch segment); a filter method's fold to |k| = 32 there,
    // the rest by the tails' mean level (test RateAutocorrelationTargetIsTheSampledProcess:
    // within 1e-5 sigma^2 of the exact discrete process to lag 1000).
    const TabulatedSpectrum t(cd.sos ? m.psd : folded_psd(s, dx, 32), band, 1 << 13);
    m.autocorrelation = [t](double xi) { return t.autocorrelation(xi); };
  }
  m.m0_band = integrate_band([&](double w) { return s.psd(w); }, band);
  m.m2_band = integrate_band([&](double w) { return w * w * s.psd(w); }, band);
  if (lines && !m.sos_omega.empty()) {
    // K lines of power A^2/2: m0 = K A^2/2, m2 = sum A^2/2 Omega_k^2 (not the integral of Phi)
    m.m0_band = m.m2_band = 0;
    for (double w : m.sos_omega) {
      m.m0_band += 0.5 * m.sos_amplitude * m.sos_amplitude;
      m.m2_band += 0.5 * m.sos_amplitude * m.sos_amplitude * w * w;
    }
  }
  if (m.autocorrelation && (cd.sos ? lines : true))
    m.rho1 = m.autocorrelation(dx) / m.autocorrelation(0.0);
  else
    m.rho1 = integrate_band([&](double w) { return s.psd(w) * std::cos(w * dx); }, band) / m.m0_band;
  return m;
}

/// Phi_y,s(Omega) of output i of the discretized model for the sampled gust spectra input_psd[j]:
/// sum_j |H_d,ij(e^{j Omega Dx})|^2 Phi_j,s(Omega), H_d(z) = C (z I - Phi)^-1 (Gamma0 + Gamma1
/// (z - 1)) + D (first-order hold).
std::function<double(double)> sampled_response_psd(const DiscreteStateSpace& d, int i, double dx,
                                                   std::vector<std::function<double(double)>> input_psd) {
  const int n = d.n_states, mi = d.n_inputs;
  return [d, n, mi, i, dx, input_psd](double w) {
    using Mat = Eigen::MatrixXcd;
    using RowMajor = Eigen::Matrix<double, -1, -1, Eigen::RowMajor>;
    const std::complex<double> z = std::polar(1.0, w * dx);
    Mat A = -Eigen::Map<const RowMajor>(d.Phi.data(), n, n).cast<std::complex<double>>();
    A.diagonal().array() += z;
    const Mat G = Eigen::Map<const RowMajor>(d.Gamma0.data(), n, mi).cast<std::complex<double>>() +
                  (z - 1.0) * Eigen::Map<const RowMajor>(d.Gamma1.data(), n, mi).cast<std::complex<double>>();
    const Mat X = A.partialPivLu().solve(G);
    double p = 0;
    for (int j = 0; j < mi; ++j) {
      std::complex<double> y = d.D[std::size_t(i * mi + j)];
      for (int k = 0; k < n; ++k) y += d.C[std::size_t(i * n + k)] * X(k, j);
      p += std::norm(y) * input_psd[std::size_t(j)](w);
    }
    return p;
  };
}

/// One model per output of `loads`, driven by the gust channels `gusts` (spectra[k] of gust k).
void append_load_channel_models(const EnsembleDescription& ensemble, const LoadsModel& loads,
                                const std::vector<ComponentSpectrum>& spectra, double gust_band,
                                std::vector<ChannelModel>& out) {
  const ContinuousStateSpace& sys = loads.system;
  const double V = loads.airspeed_fps;
  const double dx = ensemble.grid.dx_ft;
  const double nyquist = kPi / dx;
  const std::size_t n_gusts = ensemble.components.size();
  std::vector<std::pair<int, ComponentSpectrum>> in;
  std::vector<std::function<double(double)>> input_psd;
  for (std::size_t j = 0; j < loads.inputs.size(); ++j)
    for (std::size_t k = 0; k < n_gusts; ++k)
      if (ensemble.components[k].component == loads.inputs[j]) {
        in.emplace_back(int(j), spectra[k]);
        input_psd.push_back(out[k].psd);
      }
  for (int i = 0; i < sys.n_outputs; ++i) {
    ChannelModel m;
    m.name = sys.output_names[std::size_t(i)];
    m.unit = sys.output_units[std::size_t(i)];
    m.is_load = true;
    m.skip_samples = loads.skip_samples;
    // Continuous: Phi_y(Omega) = sum_j |H_ij(j Omega V)|^2 Phi_j(Omega) (spatial, per rad/ft):
    // Rice's N0 and the PSD method. Sampled: the response sequence of the discretized model to
    // the sampled gusts: what the Welch estimate, the autocovariance and the sampled crossings see.
    auto H = std::make_shared<const FrequencyResponse>(sys);
    auto continuous = [H, in, i, V](double w) {
      double p = 0;
      for (const auto& [j, sp] : in) p += std::norm((*H)(i, j, w * V)) * sp.psd(w);
      return p;
    };
    m.band_rad_per_ft = gust_band;
    m.m0_band = integrate_band(continuous, gust_band);
    m.m2_band = integrate_band([&](double w) { return w * w * continuous(w); }, gust_band);
    m.sigma_spec = std::sqrt(m.m0_band);
    // Tabulated once on [0, pi/Dx] and integrated by Simpson's rule (2^15 intervals: >= 200
    // points per period of cos(l Omega Dx) up to the longest lag, l = 256).
    const TabulatedSpectrum t(sampled_response_psd(loads.discrete, i, dx, input_psd), nyquist, 1 << 15);
    m.psd = [t](double w) { return t.psd(w); };
    m.autocorrelation = [t](double xi) { return t.autocorrelation(xi); };
    m.sigma_expected = std::sqrt(m.autocorrelation(0.0));
    m.rho1 = m.autocorrelation(dx) / m.autocorrelation(0.0);
    out.push_back(std::move(m));
  }
}

}  // namespace

double ChannelModel::n0_rice_per_ft() const {
  return m0_band > 0 ? std::sqrt(m2_band / m0_band) / (2.0 * kPi) : NAN;
}

std::vector<ChannelModel> channel_models(const EnsembleDescription& ensemble,
                                         const std::optional<LoadsModel>& loads) {
  std::vector<ChannelModel> out;
  std::vector<ComponentSpectrum> spectra;
  double gust_band = kPi / ensemble.grid.dx_ft;
  for (const ComponentDescription& cd : ensemble.components) {
    spectra.push_back(ComponentSpectrum::make(cd.component, ensemble.turbulence));
    out.push_back(gust_channel_model(ensemble, cd, spectra.back()));
    if (cd.component == Component::w && ensemble.method != Method::test_pattern)
      gust_band = out.back().band_rad_per_ft;
  }
  if (loads) append_load_channel_models(ensemble, *loads, spectra, gust_band, out);
  return out;
}

}  // namespace gustmc
