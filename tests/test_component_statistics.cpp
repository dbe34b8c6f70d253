// Streaming ensemble statistics on Gaussian AR(1) records with known autocovariance
// R_k = sigma^2 rho^k and spectrum phi(omega) = sigma^2 (1 - rho^2) dx / (pi (1 - 2 rho cos(omega
// dx) + rho^2)): moments, Welch PSD, autocovariance, crossings, and independence of the blocking.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "gust_statistics.hpp"
#include "gustmc/component_statistics.hpp"

using namespace gustmc;

namespace {

constexpr double sigma = 2.0, rho = 0.9, dx = 5.0;
constexpr std::int64_t n = 8192, R = 64, ld = 80;  // padded: blocks are read in groups of 16

// SoA block [sample][ld] of R independent AR(1) records, stationary start, fixed seed.
std::vector<float> make_block(std::uint64_t seed) {
  std::vector<float> x(static_cast<std::size_t>(n * ld));
  std::mt19937_64 g(seed);
  std::normal_distribution<double> N;
  for (std::int64_t r = 0; r < R; ++r) {
    double v = sigma * N(g);
    for (std::int64_t k = 0; k < n; ++k) {
      x[static_cast<std::size_t>(k * ld + r)] = static_cast<float>(v);
      v = rho * v + sigma * std::sqrt(1 - rho * rho) * N(g);
    }
  }
  return x;
}

double R_ar1(double lag_dx) { return sigma * sigma * std::pow(rho, lag_dx / dx); }

StatisticsOptions options() {
  StatisticsOptions o;
  o.dx = dx;
  o.welch_segment = 512;
  o.max_lag = 30;
  o.levels = {0.0, sigma, 2 * sigma};
  return o;
}

}  // namespace

TEST(ComponentStatistics, MomentsWithinTheirSamplingDistribution) {
  const auto x = make_block(7);
  ComponentStatistics s(Component::w, options());
  s.add_block(x.data(), n, ld, R);
  ASSERT_EQ(s.realizations(), R);
  // Var(sigma-hat^2) for correlated Gaussian data (Isserlis), records independent; 4.4 sigma
  // (two-sided 1e-5).
  const double v2 = stats::variance_of_sample_variance(R_ar1, n, dx) / R;
  EXPECT_NEAR(s.sigma_hat() * s.sigma_hat(), sigma * sigma, 4.4 * std::sqrt(v2));
  // A 5 % error in sigma (10 % in variance) is ~20 standard errors away: it must fail.
  EXPECT_GT(std::abs(s.sigma_hat() * s.sigma_hat() - 1.1025 * sigma * sigma), 4.4 * std::sqrt(v2));
  // Kurtosis of a Gaussian process: Var(k-hat) ~ (24/N) sum_k rho_k^4 <= (24/N)(1+rho^2)/(1-rho^2).
  const double vk = 24.0 / double(n * R) * (1 + rho * rho) / (1 - rho * rho);
  EXPECT_NEAR(s.kurtosis(), 3.0, 4.4 * std::sqrt(vk));
  EXPECT_NEAR(s.skewness(), 0.0, 4.4 * std::sqrt(15.0 / double(n * R) * (1 + rho) / (1 - rho)));
  for (double sr : s.realization_sigma()) EXPECT_GT(sr, 0.0);
}

TEST(ComponentStatistics, WelchPsdInsideChiSquareBands) {
  const auto x = make_block(8);
  ComponentStatistics s(Component::w, options());
  s.add_block(x.data(), n, ld, R);
  const auto w = s.psd().omega();
  const auto p = s.psd().psd();
  const std::size_t bins = p.size() - 2;  // all but DC and Nyquist
  const double alpha = stats::sidak_alpha(1e-4, bins);
  // The family-wise test rejects when any bin leaves its band: the true spectrum must pass, a
  // spectrum with sigma 5 % off or the correlation length 20 % off must be rejected.
  auto phi = [&](double om, double sg, double rh) {
    return sg * sg * (1 - rh * rh) * dx / (M_PI * (1 - 2 * rh * std::cos(om * dx) + rh * rh));
  };
  const double rho_long = std::exp(std::log(rho) / 1.2);  // L = -dx / ln(rho), 20 % longer
  int outside_sigma = 0, outside_L = 0;
  for (std::size_t k = 1; k + 1 < p.size(); ++k) {
    const auto [lo, hi] = stats::chi_square_ratio_band(s.psd().dof(k), alpha);
    const double ratio = p[k] / phi(w[k], sigma, rho);
    EXPECT_GE(ratio, lo) << "bin " << k;
    EXPECT_LE(ratio, hi) << "bin " << k;
    const double rs = p[k] / phi(w[k], 1.05 * sigma, rho), rl = p[k] / phi(w[k], sigma, rho_long);
    outside_sigma += (rs < lo || rs > hi);
    outside_L += (rl < lo || rl > hi);
  }
  EXPECT_GT(outside_sigma, 0) << "sigma 5 % off must be rejected (" << bins << " bins)";
  EXPECT_GT(outside_L, 0) << "L 20 % off must be rejected";
}

TEST(ComponentStatistics, AutocovarianceWithinBartlettBounds) {
  const auto x = make_block(9);
  ComponentStatistics s(Component::w, options());
  s.add_block(x.data(), n, ld, R);
  const auto c = s.autocovariance();
  ASSERT_EQ(c.size(), 31u);
  for (std::size_t k = 0; k < c.size(); ++k) {
    // Bartlett: Var(c_k) ~ (1/N) sum_m (R_m^2 + R_{m+k} R_{m-k}), over R independent records.
    double v = 0;
    for (int m = -400; m <= 400; ++m)
      v += R_ar1(std::abs(m) * dx) * R_ar1(std::abs(m) * dx) +
           R_ar1(std::abs(m + int(k)) * dx) * R_ar1(std::abs(m - int(k)) * dx);
    v /= double(n) * R;
    EXPECT_NEAR(c[k], R_ar1(double(k) * dx), 4.4 * std::sqrt(v)) << "lag " << k;
  }
}

TEST(ComponentStatistics, IndependentOfBlocking) {
  const auto x = make_block(10);
  ComponentStatistics one(Component::w, options()), two(Component::w, options());
  one.add_block(x.data(), n, ld, R);
  // The same records as two blocks of 24 and 40 realizations (sub-views of the SoA block).
  two.add_block(x.data(), n, ld, 24);
  two.add_block(x.data() + 24, n, ld, R - 24);
  EXPECT_EQ(one.sigma_hat(), two.sigma_hat());
  EXPECT_EQ(one.kurtosis(), two.kurtosis());
  EXPECT_EQ(one.psd().psd(), two.psd().psd());
  EXPECT_EQ(one.autocovariance(), two.autocovariance());
  EXPECT_EQ(one.crossings().up(), two.crossings().up());
  EXPECT_EQ(one.realization_sigma(), two.realization_sigma());
  // Crossing counts agree with a direct count.
  LevelCrossingCounter direct(options().levels);
  for (std::int64_t r = 0; r < R; ++r) direct.add_record(x.data() + r, n, ld);
  EXPECT_EQ(one.crossings().up(), direct.up());
  EXPECT_EQ(one.crossings().down(), direct.down());
}
