// The per-record statistics body (kernels/include/gustmc/kernels/record_statistics_body.hpp), which
// the CUDA backend runs one thread per realization, on the CPU scalar path: counts and extremes equal
// LevelCrossingCounter's (engine/src/level_crossings.cpp), power sums equal plain sums in sample order.
// Exact comparisons (integers, and the same double operations in the same order): no tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "gustmc/kernels/record_statistics_body.hpp"
#include "gustmc/level_crossings.hpp"

namespace {

using gustmc::LevelCrossingCounter;
using gustmc::kernels::record_statistics;
using gustmc::kernels::RecordPartials;

/// A block [n][ld] of AR(1) records (correlated, so crossings come in runs), with samples set exactly
/// on +-levels to exercise the >= / <= edges of the definition.
std::vector<float> block(std::int64_t n, std::int64_t ld, const std::vector<double>& levels) {
  std::mt19937_64 rng(12345);
  std::normal_distribution<double> z(0.0, 1.0);
  std::vector<float> x(static_cast<std::size_t>(n * ld));
  for (std::int64_t r = 0; r < ld; ++r) {
    double v = 0;
    for (std::int64_t k = 0; k < n; ++k) {
      v = 0.9 * v + 0.6 * z(rng);
      x[static_cast<std::size_t>(k * ld + r)] = static_cast<float>(v);
    }
    for (std::int64_t k = 5 + r; k < n; k += 37)  // exact ties, both signs
      x[static_cast<std::size_t>(k * ld + r)] =
          static_cast<float>((k % 2 ? 1.0 : -1.0) * levels[static_cast<std::size_t>(k) % levels.size()]);
  }
  return x;
}

TEST(RecordStatisticsBody, MatchesLevelCrossingCounterAndPlainSums) {
  const std::vector<double> levels = {0.0, 0.5, 1.0, 1.5, 2.5};  // floats exactly: ties are exact
  const std::int64_t n = 3001, ld = 24;
  const std::vector<float> x = block(n, ld, levels);
  std::int64_t total_up = 0;
  for (std::int64_t r = 0; r < ld; ++r) {
    RecordPartials p;
    record_statistics<float>(x.data() + r, n, ld, levels.data(), static_cast<int>(levels.size()), p);
    LevelCrossingCounter ref(levels);
    ref.add_record(x.data() + r, n, ld);
    double s1 = 0, s2 = 0, s3 = 0, s4 = 0;
    for (std::int64_t k = 0; k < n; ++k) {
      const double v = x[static_cast<std::size_t>(k * ld + r)], v2 = v * v;
      s1 += v;
      s2 += v2;
      s3 += v2 * v;
      s4 += v2 * v2;
    }
    EXPECT_EQ(p.samples, n);
    EXPECT_EQ(p.s1, s1) << r;
    EXPECT_EQ(p.s2, s2) << r;
    EXPECT_EQ(p.s3, s3) << r;
    EXPECT_EQ(p.s4, s4) << r;
    EXPECT_EQ(p.max, ref.record_max()[0]) << r;
    EXPECT_EQ(p.min, ref.record_min()[0]) << r;
    for (std::size_t i = 0; i < levels.size(); ++i) {
      EXPECT_EQ(p.up[i], ref.up()[i]) << "record " << r << " level " << levels[i];
      EXPECT_EQ(p.down[i], ref.down()[i]) << "record " << r << " level " << levels[i];
      total_up += p.up[i];
    }
    for (std::size_t i = levels.size(); i < static_cast<std::size_t>(gustmc::kernels::record_max_levels); ++i)
      EXPECT_EQ(p.up[i] + p.down[i], 0);  // unused counters stay zero
  }
  EXPECT_GT(total_up, 1000);  // the records do cross: the comparison above is not vacuous
}

TEST(RecordStatisticsBody, ShortRecords) {
  const double levels[] = {0.25};
  const float one[] = {0.5f};
  RecordPartials p;
  record_statistics<float>(one, 1, 1, levels, 1, p);
  EXPECT_EQ(p.samples, 1);
  EXPECT_EQ(p.max, 0.5);
  EXPECT_EQ(p.min, 0.5);
  EXPECT_EQ(p.up[0] + p.down[0], 0);  // one sample: no interval
  const float two[] = {0.0f, 0.25f, -0.25f};  // x_k < y <= x_{k+1}, then x_k > -y >= x_{k+1}
  record_statistics<float>(two, 3, 1, levels, 1, p);
  EXPECT_EQ(p.up[0], 1);
  EXPECT_EQ(p.down[0], 1);
  EXPECT_EQ(p.s1, 0.0);
  EXPECT_EQ(p.s2, 0.125);
  record_statistics<float>(two, 0, 1, levels, 1, p);
  EXPECT_EQ(p.samples, 0);
  EXPECT_EQ(p.s2, 0.0);
}

}  // namespace
