// Monte Carlo against the PSD method of CS-25.341(b) for the example airplane (a rigid 747 in
// plunge and pitch, loads.model = example-747) driven by exact Gaussian Dryden w, and the counted
// exceedance curve of that w against the sampled-Gaussian prediction; deliberately wrong inputs
// (sigma 5 % off, L 20 % off) fail the same checks.
#include <gtest/gtest.h>

#include <boost/math/special_functions/owens_t.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "gust_statistics.hpp"
#include "gustmc/block_scheduler.hpp"
#include "gustmc/ensemble_analysis.hpp"
#include "gustmc/generator_factory.hpp"
#include "gustmc/pattern_ensemble.hpp"
#include "gustmc/psd_loads.hpp"
#include "gustmc/run_config.hpp"

using namespace gustmc;

namespace {

// 256 realizations of 200 s (100,000 ft at 500 ft/s, Dx = 4 ft): dryden-exact samples the
// continuous Dryden process exactly, so the response differs from the PSD method only by the
// first-order-hold discretization (O((omega dt)^2), dt = 8 ms) and by sampling error.
RunConfig config() {
  RunSettings s;
  s.set("turbulence.model", std::string("dryden"));
  s.set("generator.method", std::string("dryden-exact"));
  s.set("run.components", std::vector<std::string>{"w"});
  s.set("run.realizations", std::int64_t{256});
  s.set("run.seed", std::int64_t{20261214});
  s.set("loads.model", std::string("example-747"));
  return resolve_run_config(s);
}

struct Study {
  RunConfig cfg = config();
  AnalysisResults res;
  Study() {
    const auto gen = make_generator(cfg);
    EnsembleAnalysis an(gen->description(), cfg.analysis, make_loads_model(cfg));
    const std::int64_t block = 64;
    EnsembleBuffer buf(*gen, block);
    for (std::int64_t r0 = 0; r0 < cfg.realizations; r0 += block) {
      generate_parallel(*gen, cfg.seed, std::uint64_t(r0), block, buf.view());
      an.write_block(r0, block, buf.view());
    }
    res = an.results();
  }
  const ChannelResult& channel(const std::string& name) const {
    for (const ChannelResult& c : res.channels)
      if (c.model.name == name) return c;
    throw std::runtime_error("no channel " + name);
  }
};

const Study& study() {
  static const Study s;
  return s;
}

constexpr double kZ = 3.89;  // two-sided 1e-4

// The analysis reports 95 % intervals (normal, 1.96 standard errors): |psd - mc| inside the same
// interval widened to the 1e-4 level.
bool inside_1e4(double psd, double mc, double lo, double hi) {
  return std::fabs(psd - mc) <= kZ / 1.959964 * std::max(mc - lo, hi - mc);
}

PsdResponse psd_method(const RunConfig& cfg, double sigma_scale, double L_scale) {
  const auto loads = make_loads_model(cfg);
  TurbulenceParameters p = cfg.parameters;
  ComponentSpectrum w(SpectrumShape::dryden_lateral, p.sigma_w_fps * sigma_scale, p.L_w_ft * L_scale);
  return psd_response(loads->system, 0, {{0, w}}, p.airspeed_fps,
                      3.141592653589793 / cfg.grid.dx_ft * p.airspeed_fps, p.sigma_w_fps);
}

}  // namespace

TEST(LoadsMonteCarlo, SigmaAndAbarAgreeWithThePsdMethod) {
  const Study& s = study();
  const ChannelResult& nz = s.channel("delta_nz");
  const double se = stats::mean_square_se(nz);
  const PsdResponse right = psd_method(s.cfg, 1.0, 1.0);
  // sigma_y^2 inside the 1e-4 band of the Monte-Carlo mean square
  EXPECT_LE(std::fabs(nz.sigma_hat * nz.sigma_hat - right.m0), kZ * se)
      << "MC " << nz.sigma_hat << " PSD " << right.sigma_y << " se(ms) " << se;
  // The comparison the analysis reports agrees at the same level.
  ASSERT_EQ(s.res.loads.size(), 2u);
  const LoadComparison& lc = s.res.loads[0];
  EXPECT_EQ(lc.output, "delta_nz");
  EXPECT_NEAR(lc.psd_sigma, right.sigma_y, 1e-9 * right.sigma_y);
  EXPECT_TRUE(inside_1e4(lc.psd_a_bar, lc.mc_a_bar, lc.mc_a_bar_lo, lc.mc_a_bar_hi));
  // A 5 % error in sigma_w moves sigma_y by 5 %: far outside the band.
  const PsdResponse wrong_sigma = psd_method(s.cfg, 1.05, 1.0);
  EXPECT_GT(std::fabs(nz.sigma_hat * nz.sigma_hat - wrong_sigma.m0), kZ * se);
  // N0 of the response: the zero up-crossing count against the rate a record sampled at dt has
  // for the PSD method's spectrum (arccos(rho1) / (2 pi dt), exact for a sampled Gaussian
  // sequence), within the 1e-4 band of the count's between-record standard error. Rice's
  // continuous N0 counts the crossings a sampled record misses within a step (3 % more here) and
  // fails the same check.
  ASSERT_EQ(nz.levels[0], 0.0);
  const double T_s = double(nz.intervals) * s.cfg.grid.dx_ft / s.cfg.parameters.airspeed_fps;
  EXPECT_LE(std::fabs(double(nz.up[0]) - lc.psd_n0_sampled_per_s * T_s), kZ * nz.up_count_se[0])
      << nz.up[0] << " vs " << lc.psd_n0_sampled_per_s * T_s;
  EXPECT_GT(std::fabs(double(nz.up[0]) - right.n0_per_s * T_s), kZ * nz.up_count_se[0])
      << nz.up[0] << " vs " << right.n0_per_s * T_s;
}

// The scale length is seen in the gust itself: the zero up-crossing rate of the sampled w is
// 2 T(0, a) = arccos(rho1) / (2 pi) per step with rho1 = R(Dx)/sigma^2, and R depends on L_w.
TEST(LoadsMonteCarlo, WrongScaleLengthFailsTheCrossingCount) {
  const Study& s = study();
  const ChannelResult& w = s.channel("w");
  const TurbulenceParameters& p = s.cfg.parameters;
  auto mean_count = [&](double L) {
    const ComponentSpectrum sp(SpectrumShape::dryden_lateral, p.sigma_w_fps, L);
    const double rho = sp.autocorrelation(s.cfg.grid.dx_ft) / sp.autocorrelation(0.0);
    return double(w.intervals) * std::acos(rho) / (2 * 3.141592653589793);
  };
  ASSERT_EQ(w.levels[0], 0.0);
  EXPECT_LE(std::fabs(double(w.up[0]) - mean_count(p.L_w_ft)), kZ * w.up_count_se[0]);
  EXPECT_GT(std::fabs(double(w.up[0]) - mean_count(1.2 * p.L_w_ft)), kZ * w.up_count_se[0]);
}

TEST(LoadsMonteCarlo, DesignLoadByBothMethods) {
  const LoadComparison& lc = study().res.loads[0];
  // Limit load 1 g +/- U_sigma A-bar with U_sigma,ref at 5,000 ft = 90 - 11 (5/24) ft/s
  // (CS-25.341(b)(3), F_g = 1)
  EXPECT_NEAR(lc.psd_limit_increment, (90.0 - 11.0 * 5.0 / 24.0) * lc.psd_a_bar, 1e-12);
  EXPECT_TRUE(inside_1e4(lc.psd_limit_increment, lc.mc_limit_increment, lc.mc_limit_lo,
                         lc.mc_limit_hi));
  // The level exceeded 2e-5 times per hour, by Rice from each method's sigma and N0.
  EXPECT_NEAR(lc.psd_design_level,
              lc.psd_sigma * std::sqrt(2 * std::log(lc.psd_n0_per_s * 3600 / 2e-5)), 1e-12);
  EXPECT_TRUE(inside_1e4(lc.psd_design_level, lc.mc_design_level, lc.mc_design_lo,
                         lc.mc_design_hi));
  // sigma_w 5 % off moves both loads by 5 %: outside
  EXPECT_FALSE(inside_1e4(1.05 * lc.psd_limit_increment, lc.mc_limit_increment, lc.mc_limit_lo,
                          lc.mc_limit_hi));
}

TEST(LoadsMonteCarlo, GustExceedanceMatchesTheSampledGaussianRate) {
  const Study& s = study();
  const ChannelResult& w = s.channel("w");
  const double alpha = stats::sidak_alpha(1e-4, 2 * w.levels.size());
  const double sig = w.model.sigma_expected, dx = s.cfg.grid.dx_ft;
  auto expected = [&](double y, double sigma) {
    // exact mean count of x_k < y <= x_{k+1} for the Gaussian sequence: intervals * 2 T(h, a)
    const double rho = w.model.rho1;
    return double(w.intervals) * 2.0 *
           boost::math::owens_t(y / sigma, std::sqrt((1 - rho) / (1 + rho)));
  };
  int wrong_fails = 0;
  for (std::size_t k = 0; k < w.levels.size(); ++k) {
    const double y = w.levels[k];
    const double mu = expected(y, sig);
    EXPECT_NEAR(mu, w.rate_discrete_per_ft[k] * dx * double(w.intervals), 1e-6 * mu + 1e-9);
    // 256 independent records: the total count is normal with the between-record variance
    // (over-dispersed against Poisson: a record's low-frequency content moves all its crossings).
    if (mu < 50) continue;
    const double z = stats::normal_quantile(1 - alpha / 2);
    EXPECT_LE(std::fabs(double(w.up[k]) - mu), z * w.up_count_se[k]) << "level " << y / sig;
    EXPECT_LE(std::fabs(double(w.down[k]) - mu), z * w.down_count_se[k]) << "level -" << y / sig;
    wrong_fails += std::fabs(double(w.up[k]) - expected(y, 1.05 * sig)) > z * w.up_count_se[k];
  }
  EXPECT_GE(wrong_fails, 3) << "a 5 % error in sigma must fail at the upper levels";
}

// The Welch PSD of exact Dryden w and of the 747's response against its expectation for the
// spectrum of the sampled sequence (aliased gust spectrum; |H_d|^2 of the discretized model; seen
// through the Hann window), every bin 1 ... N/2 - 1 inside its chi-square band at a family-wise
// 1e-4 (Sidak over the bins); a 20 % error in L_w puts bins outside.
TEST(LoadsMonteCarlo, WelchPsdInsideChiSquareBands) {
  const Study& s = study();
  for (const char* name : {"w", "delta_nz"}) {
    const ChannelResult& c = s.channel(name);
    const double alpha = stats::sidak_alpha(1e-4, c.omega.size() - 1);
    std::size_t outside = 0;
    for (std::size_t k = 1; k + 1 < c.omega.size(); ++k) {
      const auto [lo, hi] = stats::chi_square_ratio_band(c.psd_dof[k], alpha);
      const double ratio = c.psd_hat[k] / c.psd_expected[k];
      outside += ratio < lo || ratio > hi;
    }
    EXPECT_EQ(outside, 0u) << name;
  }
  // The same check against the Welch expectation for L_w 20 % too long (computed here the way
  // the analysis does: E|X_k|^2 = sum_m c_w[m] R(m Dx) cos(2 pi k m / N), Hann window).
  const ChannelResult& w = s.channel("w");
  const TurbulenceParameters& p = s.cfg.parameters;
  const ComponentSpectrum wrong(SpectrumShape::dryden_lateral, p.sigma_w_fps, 1.2 * p.L_w_ft);
  const std::size_t N = 2 * (w.omega.size() - 1);
  std::vector<double> win(N), cw(N, 0.0);
  double wpow = 0;
  for (std::size_t j = 0; j < N; ++j) {
    win[j] = 0.5 * (1 - std::cos(2 * 3.141592653589793 * double(j) / double(N)));
    wpow += win[j] * win[j];
  }
  for (std::size_t m = 0; m < N; ++m)
    for (std::size_t j = 0; j + m < N; ++j) cw[m] += win[j] * win[j + m];
  const double alpha = stats::sidak_alpha(1e-4, w.omega.size() - 2);
  std::size_t outside = 0;
  for (std::size_t k = 1; k + 1 < w.omega.size(); ++k) {
    double e = cw[0] * wrong.autocorrelation(0.0);
    for (std::size_t m = 1; m < N; ++m)
      e += 2 * cw[m] * wrong.autocorrelation(double(m) * s.cfg.grid.dx_ft) *
           std::cos(2 * 3.141592653589793 * double(k * m % N) / double(N));
    e *= 2 * s.cfg.grid.dx_ft / (2 * 3.141592653589793 * wpow);
    // the aliased part is the same for both L (it is < 1 % below Nyquist/4): compare there
    if (k > N / 8) break;
    const auto [lo, hi] = stats::chi_square_ratio_band(w.psd_dof[k], alpha);
    const double ratio = w.psd_hat[k] / e;
    outside += ratio < lo || ratio > hi;
  }
  EXPECT_GT(outside, 10u);
}
