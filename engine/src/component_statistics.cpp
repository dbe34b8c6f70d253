#include "gustmc/component_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <unsupported/Eigen/FFT>

#include "gustmc/error.hpp"

namespace gustmc {
namespace {

struct RecordResult {
  double s1 = 0, s2 = 0, s3 = 0, s4 = 0;
  std::vector<double> bins, acov;
  std::size_t segments = 0;
};

// Unbiased autocovariance of one record at lags 0 ... max_lag by zero-padded FFT
// (Wiener-Khinchin): c_l = (1/(n - l)) sum_k x_k x_{k+l}.
void autocovariance_fft(const std::vector<double>& x, std::size_t max_lag,
                        Eigen::FFT<double>& fft, std::vector<double>& out) {
  const std::size_t n = x.size();
  std::size_t m = 1;
  while (m < 2 * n) m <<= 1;
  std::vector<double> padded(m, 0.0);
  std::copy(x.begin(), x.end(), padded.begin());
  std::vector<std::complex<double>> X;
  fft.fwd(X, padded);
  for (auto& z : X) z = std::norm(z);
  std::vector<double> r;
  fft.inv(r, X);
  out.resize(max_lag + 1);
  for (std::size_t l = 0; l <= max_lag && l < n; ++l) out[l] = r[l] / double(n - l);
}

}  // namespace

ComponentStatistics::ComponentStatistics(Component c, StatisticsOptions options)
    : ComponentStatistics(std::string(component_name(c)), std::move(options)) {}

ComponentStatistics::ComponentStatistics(std::string name, StatisticsOptions options)
    : name_(std::move(name)),
      opt_(std::move(options)),
      welch_(opt_.welch_segment ? opt_.welch_segment : 8, opt_.dx),
      acov_sum_(opt_.max_lag ? opt_.max_lag + 1 : 0, 0.0),
      crossings_(opt_.levels) {
  require(opt_.skip_samples >= 0, "analysis.skip_samples", double(opt_.skip_samples), "[0, samples)");
}

void ComponentStatistics::add_block(const float* data, std::int64_t n_samples, std::int64_t ld,
                                    std::int64_t count) {
  const std::int64_t n = n_samples - opt_.skip_samples;
  require(n >= 2, "analysis.skip_samples", double(opt_.skip_samples),
          "[0, samples - 2] (nothing left to analyse)");
  if (n_used_ && n != n_used_)
    throw Error(Errc::invalid_input, "analysis", "blocks of different record lengths");
  n_used_ = n;
  const float* base = data + opt_.skip_samples * ld;
  const std::size_t bins = opt_.welch_segment ? opt_.welch_segment / 2 + 1 : 0;
  const bool do_psd = opt_.welch_segment && std::size_t(n) >= opt_.welch_segment;
  std::vector<RecordResult> res(static_cast<std::size_t>(count));
  std::vector<LevelCrossingCounter> cross(static_cast<std::size_t>(count), LevelCrossingCounter(opt_.levels));
#pragma omp parallel
  {
    WelchPsd local(opt_.welch_segment ? opt_.welch_segment : 8, opt_.dx);
    Eigen::FFT<double> fft;
    std::vector<double> x(static_cast<std::size_t>(n));
#pragma omp for schedule(dynamic, 4)
    for (std::int64_t r = 0; r < count; ++r) {
      RecordResult& o = res[static_cast<std::size_t>(r)];
      for (std::int64_t k = 0; k < n; ++k) {
        const double v = base[k * ld + r];
        x[static_cast<std::size_t>(k)] = v;
        const double v2 = v * v;
        o.s1 += v;
        o.s2 += v2;
        o.s3 += v2 * v;
        o.s4 += v2 * v2;
      }
      if (do_psd) {
        o.bins.assign(bins, 0.0);
        o.segments = local.record_sums(base + r, std::size_t(n), ld, o.bins.data());
      }
      if (opt_.max_lag) autocovariance_fft(x, opt_.max_lag, fft, o.acov);
      cross[static_cast<std::size_t>(r)].add_record(x.data(), n);
    }
  }
  for (std::int64_t r = 0; r < count; ++r) {  // fixed order
    const RecordResult& o = res[static_cast<std::size_t>(r)];
    s1_ += o.s1;
    s2_ += o.s2;
    s3_ += o.s3;
    s4_ += o.s4;
    sigma_r_.push_back(std::sqrt(o.s2 / double(n)));
    if (do_psd) welch_.add_record_sums(o.bins.data(), o.segments);
    for (std::size_t l = 0; l < acov_sum_.size(); ++l) acov_sum_[l] += o.acov[l];
    crossings_.merge(cross[static_cast<std::size_t>(r)]);
  }
}

double ComponentStatistics::mean() const { return s1_ / (double(n_used_) * double(realizations())); }
double ComponentStatistics::sigma_hat() const {
  return std::sqrt(s2_ / (double(n_used_) * double(realizations())));
}
double ComponentStatistics::skewness() const {
  const double N = double(n_used_) * double(realizations());
  return (s3_ / N) / std::pow(s2_ / N, 1.5);
}
double ComponentStatistics::kurtosis() const {
  const double N = double(n_used_) * double(realizations());
  return (s4_ / N) / std::pow(s2_ / N, 2.0);
}
std::vector<double> ComponentStatistics::autocovariance() const {
  std::vector<double> a(acov_sum_);
  for (double& v : a) v /= double(realizations());
  return a;
}

}  // namespace gustmc
