// Statistical test helpers shared by the generator tests: Welch PSD estimates with their equivalent
// degrees of freedom, chi-square and Poisson bands, the sampling variance of a variance estimate for
// correlated Gaussian data, Sidak correction. Tolerances in tests are built from these, never guessed.
#pragma once
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/poisson.hpp>
#include <cmath>
#include <cstddef>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

#include "gustmc/analysis_results.hpp"
#include "gustmc/welch_psd.hpp"

namespace gustmc::stats {

/// Ensemble-averaged one-sided Welch PSD (Hann, 50 % overlap) with equivalent dof: the engine's
/// estimator (engine/include/gustmc/welch_psd.hpp, itself tested on AR(1) ensembles of known
/// spectrum in test_component_statistics.cpp).
using WelchAccumulator = gustmc::WelchPsd;

/// [lo, hi] such that psd_hat / psd lies inside with probability 1 - alpha when psd_hat is
/// psd * chi2(dof) / dof.
inline std::pair<double, double> chi_square_ratio_band(double dof, double alpha) {
  boost::math::chi_squared d(dof);
  return {boost::math::quantile(d, 0.5 * alpha) / dof,
          boost::math::quantile(d, 1.0 - 0.5 * alpha) / dof};
}

/// Per-test significance so that `tests` independent tests have family-wise level family_alpha.
inline double sidak_alpha(double family_alpha, std::size_t tests) {
  return 1.0 - std::pow(1.0 - family_alpha, 1.0 / double(tests));
}

inline double normal_quantile(double p) {
  return boost::math::quantile(boost::math::normal(), p);
}

/// Two-sided band [lo, hi] for a Poisson count with the given mean at significance alpha.
inline std::pair<double, double> poisson_band(double mean, double alpha) {
  boost::math::poisson d(mean);
  return {boost::math::quantile(d, 0.5 * alpha), boost::math::quantile(boost::math::complement(d, 0.5 * alpha))};
}

/// Var(s2) of s2 = (1/n) sum x_i^2 for a zero-mean stationary Gaussian sequence with autocovariance
/// R(lag), lag in units of dx (Isserlis: Cov(x_i^2, x_j^2) = 2 R_ij^2):
///   Var(s2) = (2/n^2) [n R_0^2 + 2 sum_{k=1}^{n-1} (n - k) R_k^2].
/// The sum stops after 1000 consecutive lags with |R_k| < 1e-9 R_0.
inline double variance_of_sample_variance(const std::function<double(double)>& R, std::size_t n,
                                          double dx) {
  const double r0 = R(0.0);
  double sum = double(n) * r0 * r0;
  std::size_t quiet = 0;
  for (std::size_t k = 1; k < n && quiet < 1000; ++k) {
    const double rk = R(double(k) * dx);
    sum += 2.0 * double(n - k) * rk * rk;
    quiet = std::abs(rk) < 1e-9 * std::abs(r0) ? quiet + 1 : 0;
  }
  return 2.0 * sum / (double(n) * double(n));
}

/// Sample autocovariance (mean taken as zero) at lags 0..max_lag of one record.
template <class T>
std::vector<double> sample_autocovariance(const T* x, std::size_t n, std::size_t max_lag,
                                          std::ptrdiff_t stride = 1) {
  std::vector<double> c(max_lag + 1, 0.0);
  for (std::size_t k = 0; k <= max_lag && k < n; ++k) {
    double s = 0;
    for (std::size_t i = 0; i + k < n; ++i)
      s += double(x[static_cast<std::ptrdiff_t>(i) * stride]) *
           double(x[static_cast<std::ptrdiff_t>(i + k) * stride]);
    c[k] = s / double(n - k);
  }
  return c;
}

/// Standard error of the ensemble mean square of an analysed channel from its per-realization
/// mean squares (independent realizations: exact for the estimator, whatever the correlation
/// within a record).
inline double mean_square_se(const ChannelResult& c) {
  const double R = double(c.realization_sigma.size());
  double m = 0, v = 0;
  for (double s : c.realization_sigma) m += s * s;
  m /= R;
  for (double s : c.realization_sigma) v += (s * s - m) * (s * s - m);
  return std::sqrt(v / (R - 1) / R);
}

}  // namespace gustmc::stats
