#include "gustmc/ensemble_analysis.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/special_functions/bessel.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <boost/math/special_functions/owens_t.hpp>
#include <cmath>
#include <exception>
#include <cstdio>
#include <memory>
#include <numbers>
#include <sstream>

#include "gustmc/error.hpp"
#include "gustmc/psd_loads.hpp"
#include "gustmc/spectrum.hpp"

namespace gustmc {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kZ95 = 1.959963984540054;  // two-sided 95 % normal quantile

/// int_lo^hi f by Gauss-Kronrod over decades (the spectra have structure at 1/L, at the response
/// modes and at the band edge, decades apart).
template <class F>
double integrate_band(const F& f, double hi) {
  using boost::math::quadrature::gauss_kronrod;
  double sum = 0, lo = 0;
  for (double b = hi * 1e-7; lo < hi; b = std::min(hi, b * 10)) {
    sum += gauss_kronrod<double, 31>::integrate(f, lo, b, 10, 1e-11);
    lo = b;
  }
  return sum;
}

const Attribute* find_attribute(const std::vector<Attribute>& a, const std::string& name) {
  for (const Attribute& x : a)
    if (x.name == name) return &x;
  return nullptr;
}
double attribute_number(const std::vector<Attribute>& a, const std::string& name, double fallback) {
  const Attribute* x = find_attribute(a, name);
  if (!x) return fallback;
  if (auto* d = std::get_if<double>(&x->value)) return *d;
  if (auto* i = std::get_if<std::int64_t>(&x->value)) return double(*i);
  return fallback;
}
std::vector<double> attribute_vector(const std::vector<Attribute>& a, const std::string& name) {
  const Attribute* x = find_attribute(a, name);
  if (!x) return {};
  if (auto* v = std::get_if<std::vector<double>>(&x->value)) return *v;
  if (auto* d = std::get_if<double>(&x->value)) return {*d};
  return {};
}

/// Garwood's exact 95 % interval for a Poisson mean given a count n.
std::pair<double, double> poisson_ci(std::int64_t n) {
  const double lo = n == 0 ? 0.0 : boost::math::gamma_p_inv(double(n), 0.025);
  const double hi = boost::math::gamma_p_inv(double(n) + 1.0, 0.975);
  return {lo, hi};
}

/// P(x_k < y <= x_{k+1}) for a zero-mean stationary Gaussian sequence of variance sigma^2 and lag-1
/// correlation rho: Phi(h) - Phi2(h, h; rho) = 2 T(h, sqrt((1 - rho)/(1 + rho))), h = y/sigma
/// (Owen 1956, the bivariate normal on the diagonal).
double sampled_upcrossing_probability(double y, double sigma, double rho) {
  return 2.0 * boost::math::owens_t(y / sigma, std::sqrt((1.0 - rho) / (1.0 + rho)));
}

bool is_sos(const std::string& method) { return method.rfind("sos-", 0) == 0; }

// J0 in double (Boost's default promotes to long double, whose large-argument sin/cos dominate).
double bessel_j0(double x) {
  using namespace boost::math::policies;
  return boost::math::cyl_bessel_j(0, x, policy<promote_double<false>>());
}

/// Density at y of A sum_k sin(theta_k), K independent uniform phases: (1/pi) int_0^inf cos(s y)
/// J0(A s)^K ds (the characteristic function of one term is J0(A s)).
double sos_density(double y, double A, int K) {
  using boost::math::quadrature::gauss_kronrod;
  auto f = [&](double x) { return std::cos(x / A * y) * std::pow(bessel_j0(x), K); };
  // |J0(x)| <= (2 / (pi x))^(1/2): J0^K < 1e-17 beyond x = (2/pi) e^(78/K) (x = 5 for K = 100)
  const double x_end = std::min(200.0, std::max(5.0, 2.0 / kPi * std::exp(78.0 / K)) + 1.0);
  double sum = 0;
  for (double x = 0; x < x_end; x += 1.0) sum += gauss_kronrod<double, 31>::integrate(f, x, x + 1.0, 5, 1e-12);
  return sum / (A * kPi);
}

/// E|Y'| for Y' = A sum_k Omega_k cos(theta_k): (2/pi) int_0^inf (1 - prod_k J0(A Omega_k t)) / t^2
/// dt, t in units of 1/sigma' (sigma'^2 = sum A^2 Omega_k^2 / 2), the tail beyond T as 1/T.
double sos_abs_derivative(double A, const std::vector<double>& omega) {
  using boost::math::quadrature::gauss_kronrod;
  double m2 = 0;
  for (double w : omega) m2 += 0.5 * A * A * w * w;
  const double sd = std::sqrt(m2);
  auto f = [&](double u) {
    if (u == 0) return 0.5;  // (1 - prod) / t^2 -> m2 / 2, in units of sd^2
    const double t = u / sd;
    double prod = 1;
    for (double w : omega) prod *= bessel_j0(A * w * t);
    return (1.0 - prod) / (u * u);
  };
  constexpr double T = 400.0;
  double sum = 0;
  for (double u = 0; u < T; u += (u < 20 ? 0.5 : 10.0))
    sum += gauss_kronrod<double, 31>::integrate(f, u, u + (u < 20 ? 0.5 : 10.0), 5, 1e-10);
  return 2.0 / kPi * (sum + 1.0 / T) * sd;
}

/// A one-sided spectrum Phi on [0, band] tabulated at N + 1 nodes (N even), with the spectrum
/// (linear between nodes) and the autocorrelation R(xi) = int_0^band Phi(Omega) cos(Omega xi)
/// dOmega by Simpson's rule on the nodes: the sampled sequence's R at lag l is R(l Dx) when band
/// is the Nyquist frequency pi/Dx and Phi the folded spectrum (or an SoS's band-limited one).
struct TabulatedSpectrum {
  std::shared_ptr<const std::vector<double>> table;
  double h = 0;
  int N = 0;
  TabulatedSpectrum(const std::function<double(double)>& phi, double band, int n) : h(band / n), N(n) {
    auto t = std::make_shared<std::vector<double>>(std::size_t(n) + 1);
    // Independent nodes (a loads output's are each a complex solve): on every core, before the run.
#pragma omp parallel for schedule(static) if (n >= 8192)
    for (int k = 0; k <= n; ++k) (*t)[std::size_t(k)] = phi(h * k);
    table = std::move(t);
  }
  double psd(double w) const {
    const std::vector<double>& t = *table;
    const double u = std::clamp(w / h, 0.0, double(N));
    const int k = std::min(int(u), N - 1);
    return t[std::size_t(k)] + (u - k) * (t[std::size_t(k + 1)] - t[std::size_t(k)]);
  }
  double autocorrelation(double xi) const {
    // cos(k h xi) by the Chebyshev recurrence c_{k+1} = 2 cos(h xi) c_k - c_{k-1} (re-seeded
    // every 1024 steps against drift): one multiply-add per node instead of a cos.
    const std::vector<double>& t = *table;
    const double c1 = std::cos(h * xi);
    double sum = 0, c_prev = 0, c = 1;
    for (int k = 0; k <= N; ++k) {
      if (k % 1024 == 0) {
        c = std::cos(h * k * xi);
        c_prev = std::cos(h * (k - 1) * xi);
      }
      const double wgt = (k == 0 || k == N) ? 1.0 : (k % 2 ? 4.0 : 2.0);
      sum += wgt * t[std::size_t(k)] * c;
      const double next = 2.0 * c1 * c - c_prev;
      c_prev = c;
      c = next;
    }
    return sum * h / 3.0;
  }
};

/// The spectrum of the sampled continuous process, folded about the Nyquist frequency:
/// Phi_s(Omega) = sum_k Phi(|Omega + 2 pi k / Dx|), k = -M ... M, the two tails beyond |k| = M by
/// the integral of Phi (their mean level).
std::function<double(double)> folded_psd(const ComponentSpectrum& s, double dx, int M) {
  const double fold = 2.0 * kPi / dx;
  const double tail = 2.0 * (s.variance() - s.cumulative(fold * (M + 0.5))) / fold;
  return [s, fold, tail, M](double w) {
    double p = s.psd(w);
    for (int k = 1; k <= M; ++k) p += s.psd(k * fold + w) + s.psd(k * fold - w);
    return p + tail;
  };
}

}  // namespace

double ChannelModel::n0_rice_per_ft() const {
  return m0_band > 0 ? std::sqrt(m2_band / m0_band) / (2.0 * kPi) : NAN;
}

std::vector<ChannelModel> channel_models(const RunConfig& config,
                                         const std::vector<Attribute>& gen,
                                         const std::optional<LoadsModel>& loads) {
  const double dx = config.dx_ft;
  const double nyquist = kPi / dx;
  const std::string& method = config.generator.method;
  std::vector<ChannelModel> out;
  std::vector<ComponentSpectrum> spectra;
  double gust_band = nyquist;
  for (Component c : config.components) {
    ChannelModel m;
    m.name = std::string(component_name(c));
    m.unit = std::string(component_unit(c));
    if (method == "test-pattern") {  // uniform white samples: no spectrum to compare with
      m.sigma_spec = m.sigma_expected = 1.0 / std::sqrt(12.0);
      m.band_rad_per_ft = nyquist;
      out.push_back(std::move(m));
      spectra.push_back(ComponentSpectrum::make(c, config.parameters));
      continue;
    }
    const ComponentSpectrum s = ComponentSpectrum::make(c, config.parameters);
    spectra.push_back(s);
    m.sigma_spec = std::sqrt(s.variance());
    m.psd = [s](double w) { return s.psd(w); };
    m.sigma_expected = m.sigma_spec;
    m.band_rad_per_ft = nyquist;
    const bool closed_r = c != Component::q && c != Component::r;
    if (closed_r) m.autocorrelation = [s](double xi) { return s.autocorrelation(xi); };
    if (is_sos(method)) {
      m.sos_terms = static_cast<int>(attribute_number(gen, m.name + ".terms", 0));
      m.sos_amplitude = attribute_number(gen, m.name + ".amplitude", 0);
      m.sigma_expected =
          std::sqrt(attribute_number(gen, m.name + ".generated_variance", s.variance()));
      const std::vector<double> hi = attribute_vector(gen, m.name + ".omega_hi");
      if (!hi.empty() && std::isfinite(hi.back())) m.band_rad_per_ft = std::min(hi.back(), nyquist);
      const std::vector<double> centroid = attribute_vector(gen, m.name + ".omega_centroid");
      m.sos_omega = centroid;
      if (config.generator.frequency_mode == "fixed" && !centroid.empty()) {
        // The process a fixed-frequency SoS makes: K lines of power A^2/2 (Beal Eq. 11).
        const double half_a2 = 0.5 * m.sos_amplitude * m.sos_amplitude;
        m.autocorrelation = [centroid, half_a2](double xi) {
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
    if (is_sos(method)) {
      m.psd = [s, band](double w) { return w <= band ? s.psd(w) : 0.0; };
    } else {
      m.psd = folded_psd(s, dx, 256);
    }
    if (!closed_r && !m.autocorrelation) {
      // q and r (MIL-F-8785C's rate spectra) have no closed-form R: the cosine transform of the
      // sampled spectrum by Simpson's rule, 2^13 intervals on [0, band] (>= 16 nodes per period of
      // cos(l Omega Dx) to lag 1024, a Welch segment); a filter method's fold to |k| = 32 there,
      // the rest by the tails' mean level (test RateAutocorrelationTargetIsTheSampledProcess:
      // within 1e-5 sigma^2 of the exact discrete process to lag 1000).
      const TabulatedSpectrum t(is_sos(method) ? m.psd : folded_psd(s, dx, 32), band, 1 << 13);
      m.autocorrelation = [t](double xi) { return t.autocorrelation(xi); };
    }
    m.m0_band = integrate_band([&](double w) { return s.psd(w); }, band);
    m.m2_band = integrate_band([&](double w) { return w * w * s.psd(w); }, band);
    if (is_sos(method) && config.generator.frequency_mode == "fixed" && !m.sos_omega.empty()) {
      // K lines of power A^2/2: m0 = K A^2/2, m2 = sum A^2/2 Omega_k^2 (not the integral of Phi)
      m.m0_band = m.m2_band = 0;
      for (double w : m.sos_omega) {
        m.m0_band += 0.5 * m.sos_amplitude * m.sos_amplitude;
        m.m2_band += 0.5 * m.sos_amplitude * m.sos_amplitude * w * w;
      }
    }
    if (m.autocorrelation && (is_sos(method) ? config.generator.frequency_mode == "fixed" : true))
      m.rho1 = m.autocorrelation(dx) / m.autocorrelation(0.0);
    else
      m.rho1 = integrate_band([&](double w) { return s.psd(w) * std::cos(w * dx); }, band) / m.m0_band;
    if (c == Component::w) gust_band = band;
    out.push_back(std::move(m));
  }
  if (loads) {
    const ContinuousStateSpace& sys = loads->system;
    const double V = loads->airspeed_fps;
    std::vector<std::pair<int, ComponentSpectrum>> in;
    for (std::size_t j = 0; j < loads->inputs.size(); ++j)
      for (std::size_t k = 0; k < config.components.size(); ++k)
        if (config.components[k] == loads->inputs[j]) in.emplace_back(int(j), spectra[k]);
    for (int i = 0; i < sys.n_outputs; ++i) {
      ChannelModel m;
      m.name = sys.output_names[std::size_t(i)];
      m.unit = sys.output_units[std::size_t(i)];
      m.is_load = true;
      m.skip_samples = loads->skip_samples;
      // Continuous: Phi_y(Omega) = sum_j |H_ij(j Omega V)|^2 Phi_j(Omega) (spatial, per rad/ft):
      // Rice's N0 and the PSD method. Sampled: the response sequence of the discretized model to
      // the sampled gusts, Phi_y,s = sum_j |H_d,ij(e^{j Omega Dx})|^2 Phi_j,s(Omega) on
      // [0, pi/Dx], with H_d(z) = C (z I - Phi)^-1 (Gamma0 + Gamma1 (z - 1)) + D (first-order
      // hold): what the Welch estimate, the autocovariance and the sampled crossings see.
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
      const DiscreteStateSpace& d = loads->discrete;
      const int n = d.n_states, mi = d.n_inputs;
      std::vector<std::function<double(double)>> input_psd;
      for (const auto& [j, sp] : in)
        for (std::size_t k = 0; k < config.components.size(); ++k)
          if (config.components[k] == loads->inputs[std::size_t(j)]) input_psd.push_back(out[k].psd);
      auto sampled = [d, n, mi, i, dx, input_psd](double w) {
        using Mat = Eigen::MatrixXcd;
        const std::complex<double> z = std::polar(1.0, w * dx);
        Mat A = -Eigen::Map<const Eigen::Matrix<double, -1, -1, Eigen::RowMajor>>(d.Phi.data(), n, n)
                     .cast<std::complex<double>>();
        A.diagonal().array() += z;
        const Mat G = Eigen::Map<const Eigen::Matrix<double, -1, -1, Eigen::RowMajor>>(d.Gamma0.data(), n, mi)
                          .cast<std::complex<double>>() +
                      (z - 1.0) * Eigen::Map<const Eigen::Matrix<double, -1, -1, Eigen::RowMajor>>(
                                      d.Gamma1.data(), n, mi)
                                      .cast<std::complex<double>>();
        const Mat X = A.partialPivLu().solve(G);
        double p = 0;
        for (int j = 0; j < mi; ++j) {
          std::complex<double> y = d.D[std::size_t(i * mi + j)];
          for (int k = 0; k < n; ++k) y += d.C[std::size_t(i * n + k)] * X(k, j);
          p += std::norm(y) * input_psd[std::size_t(j)](w);
        }
        return p;
      };
      // Tabulated once on [0, pi/Dx] and integrated by Simpson's rule (2^15 intervals: >= 200
      // points per period of cos(l Omega Dx) up to the longest lag, l = 256).
      const TabulatedSpectrum t(sampled, nyquist, 1 << 15);
      m.psd = [t](double w) { return t.psd(w); };
      m.autocorrelation = [t](double xi) { return t.autocorrelation(xi); };
      m.sigma_expected = std::sqrt(m.autocorrelation(0.0));
      m.rho1 = m.autocorrelation(dx) / m.autocorrelation(0.0);
      out.push_back(std::move(m));
    }
  }
  return out;
}

EnsembleAnalysis::EnsembleAnalysis(const RunConfig& config, const std::vector<Component>& components,
                                   const std::vector<Attribute>& generator_attributes,
                                   std::optional<LoadsModel> loads)
    : config_(config), components_(components), loads_(std::move(loads)) {
  RunConfig c = config;
  c.components = components;
  models_ = channel_models(c, generator_attributes, loads_);
  std::vector<double> levels_sigma = config.analysis.levels_sigma;
  levels_sigma.push_back(0.0);  // N0 is counted at zero
  std::sort(levels_sigma.begin(), levels_sigma.end());
  levels_sigma.erase(std::unique(levels_sigma.begin(), levels_sigma.end()), levels_sigma.end());
  for (const ChannelModel& m : models_) {
    StatisticsOptions o;
    o.dx = config.dx_ft;
    o.welch_segment = std::size_t(config.analysis.welch_segment);
    o.max_lag = std::size_t(config.analysis.max_lag);
    if (o.max_lag + std::size_t(m.skip_samples) >= std::size_t(config.samples))
      o.max_lag = std::size_t(std::max<std::int64_t>(0, config.samples - m.skip_samples - 2));
    if (o.welch_segment + std::size_t(m.skip_samples) > std::size_t(config.samples)) o.welch_segment = 0;
    for (double h : levels_sigma) o.levels.push_back(h * m.sigma_expected);
    o.skip_samples = m.skip_samples;
    o.acov_realizations = config.analysis.acov_realizations;
    o.psd_realizations = config.analysis.psd_realizations;
    stats_.emplace_back(m.name, std::move(o));
  }
}

struct EnsembleAnalysis::Slot {
  std::int64_t row = -1;  // -1: free
  std::vector<std::vector<RecordStatistics>> records;  // [channel][realization in block]
  std::vector<float> loads;                            // response histories [output][sample][ld]
  std::int64_t ld = 0;                                 // realizations the slot holds
  std::int64_t prepared = 0;
  std::vector<std::uint8_t> done;  // [channel][realization]: the record is computed (in pieces or by group)
  void mark_done(std::size_t channel, std::int64_t begin, std::int64_t count);
};

EnsembleAnalysis::~EnsembleAnalysis() = default;

EnsembleAnalysis::Slot& EnsembleAnalysis::slot_for(std::int64_t row, std::int64_t rows,
                                                   std::int64_t n_samples) {
  std::lock_guard lock(slots_mutex_);
  Slot* free = nullptr;
  for (auto& s : slots_) {
    if (s->row == row) return *s;
    if (s->row < 0 && !free) free = s.get();
  }
  if (!free) free = slots_.emplace_back(std::make_unique<Slot>()).get();
  free->row = row;
  free->prepared = 0;
  free->ld = rows;
  free->records.resize(stats_.size());
  for (auto& r : free->records) r.resize(std::size_t(rows));
  free->done.assign(stats_.size() * std::size_t(rows), 0);
  // The block's response histories, where prepare_granule copies them for the /loads sink; not
  // held at all otherwise (10^6-sample records: 8 MB per realization and output).
  if (loads_ && loads_sink_)
    free->loads.assign(std::size_t(loads_->system.n_outputs * n_samples * rows), 0.0f);
  else
    free->loads.clear();
  return *free;
}

EnsembleAnalysis::Slot& EnsembleAnalysis::granule_slot(std::int64_t row, std::int64_t rows,
                                                       std::int64_t begin, std::int64_t end,
                                                       std::int64_t n_samples) {
  if (begin < 0 || end > rows || end <= begin)
    throw Error(Errc::invalid_input, "analysis", "granule outside its block");
  return slot_for(row, rows, n_samples);
}

void EnsembleAnalysis::Slot::mark_done(std::size_t channel, std::int64_t begin, std::int64_t count) {
  std::fill_n(done.begin() + std::ptrdiff_t(channel * std::size_t(ld) + std::size_t(begin)), count,
              std::uint8_t{1});
}

void EnsembleAnalysis::prepare_rows(std::int64_t row, std::int64_t begin, std::int64_t end,
                                    const BatchView<float>& block) {
  BatchView<float> rows = block;  // realizations [begin, end) of the block, as a granule
  for (auto& p : rows.component)
    if (p) p += begin;
  rows.n_realizations = end - begin;
  prepare_granule(row, block.ld, begin, end, rows);
}

void EnsembleAnalysis::prepare_granule(std::int64_t row, std::int64_t rows, std::int64_t begin,
                                       std::int64_t end, const BatchView<float>& granule) {
  const std::int64_t m = end - begin;
  Slot& s = granule_slot(row, rows, begin, end, granule.n_samples);
  std::size_t ch = 0;
  for (Component c : components_) {
    if (!granule[c]) throw Error(Errc::invalid_input, "analysis", "component missing from the block");
    if (!s.done[ch * std::size_t(s.ld) + std::size_t(begin)])
      stats_[ch].compute_records(granule[c], granule.n_samples, granule.ld, 0, m, row + begin,
                                 s.records[ch].data() + begin);
    ++ch;
  }
  if (loads_ && !s.done[ch * std::size_t(s.ld) + std::size_t(begin)]) {
    // The response of the granule in a buffer of the granule's shape (its statistics read it
    // there); copied into the block-shaped slot only for the /loads histories.
    const int p = loads_->system.n_outputs;
    const std::size_t per = std::size_t(granule.n_samples * granule.ld);
    thread_local std::vector<float> buf;
    if (buf.size() < per * std::size_t(p)) buf.resize(per * std::size_t(p));
    std::vector<float*> outs;
    for (int i = 0; i < p; ++i) outs.push_back(buf.data() + std::size_t(i) * per);
    run_loads_response_range(*loads_, granule, 0, m, outs.data());
    for (int i = 0; i < p; ++i) {
      stats_[ch].compute_records(outs[std::size_t(i)], granule.n_samples, granule.ld, 0, m,
                                 row + begin, s.records[ch].data() + begin);
      ++ch;
      if (loads_sink_) {
        const std::int64_t ld = s.ld;
        float* dst = s.loads.data() + std::size_t(i) * std::size_t(granule.n_samples * ld) + begin;
        const float* src = outs[std::size_t(i)];
        for (std::int64_t k = 0; k < granule.n_samples; ++k)
          std::copy(src + k * granule.ld, src + k * granule.ld + m, dst + k * ld);
      }
    }
  }
  std::lock_guard lock(slots_mutex_);
  s.prepared += m;
}

void EnsembleAnalysis::prepare_components(std::int64_t row, std::int64_t rows, std::int64_t begin,
                                          std::int64_t end, const BatchView<float>& granule,
                                          const std::vector<Component>& group) {
  const std::int64_t m = end - begin;
  Slot& s = granule_slot(row, rows, begin, end, granule.n_samples);
  for (std::size_t ch = 0; ch < components_.size(); ++ch) {
    const Component c = components_[ch];
    if (std::find(group.begin(), group.end(), c) == group.end()) continue;
    if (!granule[c]) throw Error(Errc::invalid_input, "analysis", "component missing from the block");
    stats_[ch].compute_records(granule[c], granule.n_samples, granule.ld, 0, m, row + begin,
                               s.records[ch].data() + begin);
    s.mark_done(ch, begin, m);
  }
}

bool EnsembleAnalysis::takes_pieces(std::int64_t row, std::int64_t begin, std::int64_t end,
                                    std::int64_t n_samples) const {
  // A loads model in pieces: one gust input (the response of a piece is then run when its
  // piece arrives) and no /loads histories to hand on.
  if (loads_ && (loads_->inputs.size() != 1 || loads_sink_)) return false;
  for (const ComponentStatistics& st : stats_)
    if (!st.streamable(n_samples, row + begin, end - begin)) return false;
  return true;
}

void EnsembleAnalysis::prepare_piece(std::int64_t row, std::int64_t rows, std::int64_t begin,
                                     std::int64_t end, const BatchView<float>& piece,
                                     const std::vector<Component>& group, std::int64_t n0,
                                     const BatchView<float>* prev) {
  const std::int64_t m = end - begin;
  Slot& s = granule_slot(row, rows, begin, end, piece.n_samples);
  for (std::size_t ch = 0; ch < components_.size(); ++ch) {
    const Component c = components_[ch];
    if (std::find(group.begin(), group.end(), c) == group.end()) continue;
    if (!piece[c] || (n0 > 0 && !(prev && (*prev)[c])))
      throw Error(Errc::invalid_input, "analysis", "component missing from the piece");
    stats_[ch].compute_record_piece(piece[c], piece.n_samples, piece.ld, 0, m, n0,
                                    n0 > 0 ? (*prev)[c] : nullptr, s.records[ch].data() + begin);
    if (n0 == 0) s.mark_done(ch, begin, m);
  }
  if (!loads_ || std::find(group.begin(), group.end(), loads_->inputs[0]) == group.end()) return;
  // The response of this piece, from the state the previous piece left (this thread makes the
  // granule's pieces in order), and its outputs' statistics; the outputs' last row is kept as
  // their `prev` for the next piece.
  const int p = loads_->system.n_outputs;
  const std::size_t per = std::size_t(piece.n_samples * piece.ld);
  thread_local std::vector<float> out_buf, out_prev;
  thread_local std::vector<double> state;
  if (out_buf.size() < per * std::size_t(p)) out_buf.resize(per * std::size_t(p));
  out_prev.resize(std::size_t(p * piece.ld));
  if (n0 == 0) state.assign(std::size_t(loads_->system.n_states * piece.ld), 0.0);
  std::vector<float*> outs;
  for (int i = 0; i < p; ++i) outs.push_back(out_buf.data() + std::size_t(i) * per);
  run_loads_response_piece(*loads_, piece, n0 > 0 ? prev : nullptr, 0, m, outs.data(), state.data());
  const std::size_t first_load = components_.size();
  for (int i = 0; i < p; ++i) {
    const std::size_t ch = first_load + std::size_t(i);
    float* last = out_prev.data() + std::size_t(i * piece.ld);
    stats_[ch].compute_record_piece(outs[std::size_t(i)], piece.n_samples, piece.ld, 0, m, n0,
                                    n0 > 0 ? last : nullptr, s.records[ch].data() + begin);
    std::copy(outs[std::size_t(i)] + (piece.n_samples - 1) * piece.ld,
              outs[std::size_t(i)] + piece.n_samples * piece.ld, last);
    if (n0 == 0) s.mark_done(ch, begin, m);
  }
}

bool EnsembleAnalysis::provides_realization_sums(Component c) const {
  for (std::size_t ch = 0; ch < components_.size(); ++ch)
    if (components_[ch] == c) return stats_[ch].options().skip_samples == 0;
  return false;
}

void EnsembleAnalysis::realization_sums(std::int64_t row, std::int64_t begin, std::int64_t end,
                                        Component c, double* sum1, double* sum2) {
  std::size_t ch = 0;
  while (ch < components_.size() && components_[ch] != c) ++ch;
  const Slot* slot = nullptr;
  {
    std::lock_guard lock(slots_mutex_);
    for (const auto& s : slots_)
      if (s->row == row) slot = s.get();
  }
  if (!slot || ch == components_.size())
    throw Error(Errc::invalid_input, "analysis", "realization sums asked before the rows were prepared");
  for (std::int64_t r = begin; r < end; ++r) {
    const RecordStatistics& o = slot->records[ch][std::size_t(r)];
    sum1[r - begin] = o.s1;
    sum2[r - begin] = o.s2;
  }
}

void EnsembleAnalysis::write_block(std::int64_t row, std::int64_t count, const BatchView<float>& block) {
  Slot* prepared = nullptr;
  {
    std::lock_guard lock(slots_mutex_);
    for (auto& s : slots_)
      if (s->row == row) prepared = s.get();
  }
  if (prepared && prepared->prepared == count) {
    for (std::size_t ch = 0; ch < stats_.size(); ++ch)
      stats_[ch].add_records(prepared->records[ch].data(), count, block.n_samples);
    if (loads_ && loads_sink_) {
      const std::size_t per = std::size_t(block.n_samples * prepared->ld);
      std::vector<float*> outs;
      for (int i = 0; i < loads_->system.n_outputs; ++i)
        outs.push_back(prepared->loads.data() + std::size_t(i) * per);
      loads_sink_(row, count, outs, prepared->ld);
    }
    realizations_ += count;
    std::lock_guard lock(slots_mutex_);
    prepared->row = -1;
    return;
  }
  if (prepared) {  // partly prepared: a driver that prepares some rows only; start again
    std::lock_guard lock(slots_mutex_);
    prepared->row = -1;
  }
  std::size_t ch = 0;
  for (Component c : components_) {
    if (!block[c]) throw Error(Errc::invalid_input, "analysis", "component missing from the block");
    stats_[ch++].add_block(block[c], block.n_samples, block.ld, count);
  }
  if (loads_) {
    const int p = loads_->system.n_outputs;
    const std::size_t per = std::size_t(block.n_samples * block.ld);
    if (load_buffer_.size() < per * std::size_t(p)) load_buffer_.assign(per * std::size_t(p), 0.0f);
    std::vector<float*> outs;
    for (int i = 0; i < p; ++i) outs.push_back(load_buffer_.data() + std::size_t(i) * per);
    run_loads_response(*loads_, block, count, outs.data());
    for (int i = 0; i < p; ++i) stats_[ch++].add_block(outs[std::size_t(i)], block.n_samples, block.ld, count);
    if (loads_sink_) loads_sink_(row, count, outs, block.ld);
  }
  realizations_ += count;
}

void EnsembleAnalysis::add_records(std::int64_t count, std::int64_t n_samples,
                                   const std::vector<const RecordStatistics*>& records) {
  if (records.size() != stats_.size())
    throw Error(Errc::invalid_input, "analysis",
                std::to_string(records.size()) + " channels of records for " +
                    std::to_string(stats_.size()) + " channels");
  for (std::size_t ch = 0; ch < stats_.size(); ++ch) stats_[ch].add_records(records[ch], count, n_samples);
  realizations_ += count;
}

AnalysisResults EnsembleAnalysis::results() const {
  AnalysisResults res;
  res.realizations = realizations_;
  res.samples = config_.samples;
  res.dx_ft = config_.dx_ft;
  res.airspeed_fps = config_.parameters.airspeed_fps;
  res.method = config_.generator.method;
  res.loads_model = loads_;
  const double dx = config_.dx_ft;
  res.flight_length_ft = config_.analysis.flight_length_ft > 0 ? config_.analysis.flight_length_ft
                                                              : dx * double(config_.samples - 1);
  for (std::size_t i = 0; i < models_.size(); ++i) {
    const ChannelModel& m = models_[i];
    const ComponentStatistics& s = stats_[i];
    ChannelResult r;
    r.model = m;
    if (s.realizations() == 0) {
      res.channels.push_back(std::move(r));
      continue;
    }
    r.sigma_hat = s.sigma_hat();
    r.mean_hat = s.mean();
    r.skewness = s.skewness();
    r.kurtosis = s.kurtosis();
    r.realization_sigma = s.realization_sigma();
    {  // 95 % interval of sigma from the spread of the per-realization mean squares
      const double R = double(r.realization_sigma.size());
      double mean = 0, m2 = 0;
      for (double x : r.realization_sigma) mean += x * x;
      mean /= R;
      for (double x : r.realization_sigma) m2 += (x * x - mean) * (x * x - mean);
      const double se = R > 1 ? std::sqrt(m2 / (R - 1) / R) : NAN;
      r.sigma_ci_lo = std::sqrt(std::max(0.0, mean - kZ95 * se));
      r.sigma_ci_hi = std::sqrt(mean + kZ95 * se);
    }
    if (s.psd().segments() > 0) {
      r.omega = s.psd().omega();
      r.psd_hat = s.psd().psd();
      std::size_t inside = 0, tested = 0;
      // The chi-square band holds for Gaussian records (the filter methods and their loads). An
      // SoS record is K lines, the same in every segment: its bins are sums of a few lines
      // (Poisson-like counts of lines per bin with randomized frequencies), so no band is tested.
      const bool lines = is_sos(config_.generator.method);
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
          for (std::size_t mm = 1; mm < N; ++mm)
            sum += 2.0 * cw[mm] * Rm[mm] * cos_table[k * mm % N];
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
    r.acov_hat = s.autocovariance();
    for (std::size_t l = 0; l < r.acov_hat.size(); ++l) {
      r.lag_ft.push_back(double(l) * dx);
      r.acov_target.push_back(m.autocorrelation ? m.autocorrelation(double(l) * dx) : NAN);
    }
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
      r.p_exceed_flight.push_back(1.0 - std::exp(-p_int / dx * res.flight_length_ft));
      if (m.sos_terms > 0 && m.sos_amplitude > 0 && !m.sos_omega.empty()) {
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
    }
    if (!r.sos_rate_error.empty()) {
      const double bound = m.sos_amplitude * m.sos_terms;
      double first_bad = NAN, worst = 0;
      for (std::size_t k = 0; k < r.levels.size(); ++k) {
        if (std::isfinite(first_bad)) break;
        if (std::fabs(r.sos_rate_error[k]) > 0.1 || r.levels[k] >= bound) {
          first_bad = r.levels[k] / sig;
          worst = r.sos_rate_error[k];
        }
      }
      if (std::isfinite(first_bad)) {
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
    }
    res.channels.push_back(std::move(r));
  }
  if (loads_) {
    const ContinuousStateSpace& sys = loads_->system;
    const double V = loads_->airspeed_fps;
    std::vector<GustInput> gusts;
    for (std::size_t j = 0; j < loads_->inputs.size(); ++j)
      gusts.push_back({int(j), ComponentSpectrum::make(loads_->inputs[j], config_.parameters)});
    const double sigma_w = config_.parameters.sigma_w_fps;
    const double rate = loads_->design_rate_per_hour;
    // The PSD method's integrals of every output at once (each a few hundred thousand |H|^2 Phi
    // evaluations; the cores are idle after the run).
    std::vector<const ChannelResult*> load_channels;
    for (const ChannelResult& ch : res.channels)
      if (ch.model.is_load) load_channels.push_back(&ch);
    std::vector<PsdResponse> psd(load_channels.size());
    std::exception_ptr failure;
#pragma omp parallel for schedule(dynamic, 1)
    for (std::size_t k = 0; k < load_channels.size(); ++k) {
      try {
        const ChannelResult& ch = *load_channels[k];
        int out = 0;
        while (sys.output_names[std::size_t(out)] != ch.model.name) ++out;
        psd[k] = psd_response(sys, out, gusts, V, ch.model.band_rad_per_ft * V, sigma_w);
      } catch (...) {
#pragma omp critical(gustmc_psd_response)
        if (!failure) failure = std::current_exception();
      }
    }
    if (failure) std::rethrow_exception(failure);
    for (std::size_t k = 0; k < load_channels.size(); ++k) {
      const ChannelResult& ch = *load_channels[k];
      LoadComparison lc;
      lc.output = ch.model.name;
      lc.unit = ch.model.unit;
      const PsdResponse& p = psd[k];
      lc.psd_sigma = p.sigma_y;
      lc.psd_a_bar = p.a_bar;
      lc.psd_n0_per_s = p.n0_per_s;
      lc.psd_omega_max_rad_s = p.omega_max_rad_s;
      lc.psd_n0_sampled_per_s = std::acos(ch.model.rho1) / (2.0 * kPi * loads_->dt_s);
      lc.psd_limit_increment = loads_->u_sigma_fps * p.a_bar;
      lc.psd_design_level = rice_level(p.n0_per_s * 3600.0, p.sigma_y, rate);
      lc.mc_sigma = ch.sigma_hat;
      lc.mc_sigma_lo = ch.sigma_ci_lo;
      lc.mc_sigma_hi = ch.sigma_ci_hi;
      lc.mc_a_bar = ch.sigma_hat / sigma_w;
      lc.mc_a_bar_lo = ch.sigma_ci_lo / sigma_w;
      lc.mc_a_bar_hi = ch.sigma_ci_hi / sigma_w;
      lc.mc_limit_increment = loads_->u_sigma_fps * lc.mc_a_bar;
      lc.mc_limit_lo = loads_->u_sigma_fps * lc.mc_a_bar_lo;
      lc.mc_limit_hi = loads_->u_sigma_fps * lc.mc_a_bar_hi;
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
      res.loads.push_back(lc);
    }
  }
  return res;
}

std::string format_analysis_table(const AnalysisResults& r) {
  std::ostringstream o;
  char b[512];
  std::snprintf(b, sizeof b,
                "analysis: %lld realizations x %lld samples, Dx = %g ft (dt = %.4g s at V = %g ft/s), "
                "%s\n",
                (long long)r.realizations, (long long)r.samples, r.dx_ft, r.dx_ft / r.airspeed_fps,
                r.airspeed_fps, r.method.c_str());
  o << b;
  std::snprintf(b, sizeof b, "  %-9s %11s %11s %11s %7s %7s %7s  %10s %10s %8s  %s\n", "channel",
                "sigma_hat", "sigma_gen", "sigma_spec", "ratio", "skew", "kurt", "N0_hat/s",
                "N0_Rice/s", "N3/Rice", "unit");
  o << b;
  for (const ChannelResult& c : r.channels) {
    const double V = r.airspeed_fps;
    double n0 = NAN, n3 = NAN;
    for (std::size_t k = 0; k < c.levels.size(); ++k) {
      const double h = c.levels[k] / c.model.sigma_expected;
      if (h == 0) n0 = c.rate_up_per_ft[k] * V;
      if (std::fabs(h - 3.0) < 1e-9) n3 = c.rate_up_per_ft[k] / c.rate_discrete_per_ft[k];
    }
    std::snprintf(b, sizeof b, "  %-9s %11.5g %11.5g %11.5g %7.4f %7.3f %7.3f  %10.4g %10.4g %8.3f  %s\n",
                  c.model.name.c_str(), c.sigma_hat, c.model.sigma_expected, c.model.sigma_spec,
                  c.sigma_hat / c.model.sigma_expected, c.skewness, c.kurtosis, n0,
                  c.model.n0_rice_per_ft() * V, n3, c.model.unit.c_str());
    o << b;
  }
  o << "  (sigma_gen: the variance the generator is built to produce; N0_Rice: Rice's N0 over "
       "[0, band] of the spectrum; N3/Rice: up-crossings of +3 sigma counted / the sampled-Gaussian "
       "prediction)\n";
  {  // the SoS tail warning once for all channels that carry it
    std::string names;
    const ChannelResult* first = nullptr;
    for (const ChannelResult& c : r.channels)
      if (!c.warnings.empty()) {
        names += (names.empty() ? "" : " ") + c.model.name;
        if (!first) first = &c;
      }
    if (first) {
      const std::string& w = first->warnings.front();
      o << "  warning (" << names << "): " << w.substr(w.find(": ") + 2) << "\n";
    }
  }
  if (!r.loads.empty() && r.loads_model) {
    const LoadsModel& lm = *r.loads_model;
    o << "loads: " << lm.description << "\n";
    std::snprintf(b, sizeof b,
                  "  PSD method (CS-25.341(b)) vs Monte Carlo [95 %% CI]; U_sigma = %g ft/s, design "
                  "rate %g per hour\n",
                  lm.u_sigma_fps, lm.design_rate_per_hour);
    o << b;
    for (const LoadComparison& l : r.loads) {
      const bool g = l.unit == "g";
      std::snprintf(b, sizeof b, "  %s [%s]:\n", l.output.c_str(), l.unit.c_str());
      o << b;
      std::snprintf(b, sizeof b, "    %-26s %12s %28s\n", "", "PSD", "Monte Carlo [95 % CI]");
      o << b;
      auto row = [&](const char* name, double psd, double mc, double lo, double hi) {
        std::snprintf(b, sizeof b, "    %-26s %12.5g %12.5g [%.5g, %.5g]\n", name, psd, mc, lo, hi);
        o << b;
      };
      row("sigma_y", l.psd_sigma, l.mc_sigma, l.mc_sigma_lo, l.mc_sigma_hi);
      row("A_bar (per ft/s)", l.psd_a_bar, l.mc_a_bar, l.mc_a_bar_lo, l.mc_a_bar_hi);
      row("N0, Rice (per s)", l.psd_n0_per_s, l.mc_n0_per_s, l.mc_n0_lo, l.mc_n0_hi);
      row("N0, sampled at dt (per s)", l.psd_n0_sampled_per_s, l.mc_n0_per_s, l.mc_n0_lo, l.mc_n0_hi);
      if (g) {
        row("limit load 1 g + U_s A_bar", 1 + l.psd_limit_increment, 1 + l.mc_limit_increment,
            1 + l.mc_limit_lo, 1 + l.mc_limit_hi);
        row("limit load 1 g - U_s A_bar", 1 - l.psd_limit_increment, 1 - l.mc_limit_increment,
            1 - l.mc_limit_hi, 1 - l.mc_limit_lo);
      } else {
        row("limit increment U_s A_bar", l.psd_limit_increment, l.mc_limit_increment,
            l.mc_limit_lo, l.mc_limit_hi);
      }
      row("level at design rate (Rice)", l.psd_design_level, l.mc_design_level, l.mc_design_lo,
          l.mc_design_hi);
    }
  }
  return o.str();
}

}  // namespace gustmc
