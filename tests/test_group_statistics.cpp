// The group statistics kernel (kernels/group_statistics_impl.hpp: explicit SIMD moments, tiled
// crossings with float counters, register-blocked lagged products) on every arch this CPU runs,
// against the definitions written as plain scalar loops: identical bits (moments and lagged sums
// in double in sample order, counts exact), for lengths that are not multiples of the tiles (64
// rows, 1024 rows, 4 lags) and levels that fall on sample values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "gustmc/kernels/cpu_arch.hpp"
#include "gustmc/kernels/group_statistics.hpp"

using namespace gustmc::kernels;

namespace {

constexpr int G = statistics_group;

struct Reference {
  double s1[G] = {}, s2[G] = {}, s3[G] = {}, s4[G] = {};
  float max[G], min[G];
  std::vector<std::int32_t> up, down;
  std::vector<double> lagged;
};

Reference reference(const std::vector<float>& x, std::int64_t n, std::int64_t ld,
                    const std::vector<float>& levels, std::int64_t lags) {
  Reference r;
  r.up.assign(levels.size() * G, 0);
  r.down.assign(levels.size() * G, 0);
  r.lagged.assign(std::size_t(lags) * G, 0.0);
  for (int g = 0; g < G; ++g) {
    r.max[g] = r.min[g] = x[std::size_t(g)];
    for (std::int64_t k = 0; k < n; ++k) {
      const float f = x[std::size_t(k * ld + g)];
      const double v = f, v2 = v * v;
      r.s1[g] += v;
      r.s2[g] += v2;
      r.s3[g] += v2 * v;
      r.s4[g] += v2 * v2;
      r.max[g] = std::max(r.max[g], f);
      r.min[g] = std::min(r.min[g], f);
      if (k + 1 < n) {
        const float q = x[std::size_t((k + 1) * ld + g)];
        for (std::size_t i = 0; i < levels.size(); ++i) {
          r.up[i * G + std::size_t(g)] += (f < levels[i]) & (q >= levels[i]);
          r.down[i * G + std::size_t(g)] += (f > -levels[i]) & (q <= -levels[i]);
        }
      }
    }
    for (std::int64_t l = 0; l < lags; ++l)
      for (std::int64_t k = 0; k + l < n; ++k)
        r.lagged[std::size_t(l * G + g)] +=
            double(x[std::size_t(k * ld + g)]) * double(x[std::size_t((k + l) * ld + g)]);
  }
  return r;
}

/// Kernel arguments writing into r (its counters and lagged sums pre-filled with garbage: the
/// kernel must overwrite them), for samples at x.
GroupStatisticsArgs args_into(Reference& r, const std::vector<float>& x, std::int64_t n,
                              std::int64_t ld, const std::vector<float>& levels, std::int64_t lags) {
  r.up.assign(levels.size() * G, -1);
  r.down.assign(levels.size() * G, -1);
  r.lagged.assign(std::size_t(lags) * G, -1.0);
  GroupStatisticsArgs a;
  a.base = x.data();
  a.n = n;
  a.ld = ld;
  a.levels = levels.data();
  a.n_levels = int(levels.size());
  a.s1 = r.s1, a.s2 = r.s2, a.s3 = r.s3, a.s4 = r.s4, a.max = r.max, a.min = r.min;
  a.up = r.up.data();
  a.down = r.down.data();
  a.lagged = lags ? r.lagged.data() : nullptr;
  a.lags = lags;
  return a;
}

/// The kernel on `arch`, its outputs in a Reference.
Reference kernel(CpuArch arch, const std::vector<float>& x, std::int64_t n, std::int64_t ld,
                 const std::vector<float>& levels, std::int64_t lags) {
  Reference r;
  group_statistics(arch, args_into(r, x, n, ld, levels, lags));
  return r;
}

void expect_equal(const Reference& got, const Reference& ref) {
  for (int g = 0; g < G; ++g) {
    EXPECT_EQ(got.s1[g], ref.s1[g]);
    EXPECT_EQ(got.s2[g], ref.s2[g]);
    EXPECT_EQ(got.s3[g], ref.s3[g]);
    EXPECT_EQ(got.s4[g], ref.s4[g]);
    EXPECT_EQ(got.max[g], ref.max[g]);
    EXPECT_EQ(got.min[g], ref.min[g]);
  }
  EXPECT_EQ(got.up, ref.up);
  EXPECT_EQ(got.down, ref.down);
  EXPECT_EQ(got.lagged, ref.lagged);
}

TEST(GroupStatistics, EveryArchGivesTheDefinitionsBitForBit) {
  const std::int64_t ld = 48;  // 16 lanes used of 48, the rest must not be read into the results
  std::mt19937 rng(20261214);
  std::normal_distribution<float> normal(0.0f, 1.5f);
  const std::vector<float> levels = {0.0f, 0.5f, 1.0f, 1.5f, 3.0f, 4.5f};
  for (std::int64_t n : {2, 3, 255, 256, 257, 1023, 1024 + 37, 2 * 1024 + 255}) {
    std::vector<float> x(std::size_t(n * ld));
    for (float& v : x) v = normal(rng);
    // Samples exactly on a level (x = y counts as reached: x_k < y <= x_{k+1}).
    for (std::int64_t k = 5; k < n; k += 7) x[std::size_t(k * ld + (k % G))] = levels[std::size_t(k % 6)];
    for (std::int64_t k = 3; k < n; k += 11) x[std::size_t(k * ld + (k % G))] = -levels[std::size_t(k % 6)];
    for (std::int64_t lags : {std::int64_t(0), std::int64_t(1), std::int64_t(7), std::min<std::int64_t>(n, 13)}) {
      const Reference ref = reference(x, n, ld, levels, lags);
      for (CpuArch arch : {CpuArch::sse2, CpuArch::avx2, CpuArch::avx512}) {
        if (!cpu_arch_available(arch)) continue;
        SCOPED_TRACE(testing::Message() << "arch " << int(arch) << " n " << n << " lags " << lags);
        expect_equal(kernel(arch, x, n, ld, levels, lags), ref);
      }
    }
  }
}

// Smooth records (slow sines of different phases and amplitudes, 1000 samples per period): most
// tiles of 64 rows reach only some levels, and the sweeps of the others are skipped; the counts,
// moments and extremes are still the definitions' bit for bit, including the pair that spans two
// tiles.
TEST(GroupStatistics, SkippedLevelsOfSmoothRecordsCountTheSame) {
  const std::int64_t ld = G;
  const std::vector<float> levels = {0.0f, 0.5f, 1.0f, 1.5f, 2.0f, 2.5f, 3.0f, 4.5f};
  for (std::int64_t n : {257, 1024 + 37, 4 * 1024 + 255}) {
    std::vector<float> x(std::size_t(n * ld));
    for (std::int64_t k = 0; k < n; ++k)
      for (int g = 0; g < G; ++g)
        x[std::size_t(k * ld + g)] = float((0.5 + 0.2 * g) * std::sin(2.0 * 3.141592653589793 * double(k) / 1000.0 + 0.4 * g));
    // a sample exactly on a level at a tile boundary (the pair (255, 256) spans two tiles of 64)
    x[std::size_t(256 * ld + 3)] = 1.0f;
    const Reference ref = reference(x, n, ld, levels, 0);
    std::int64_t crossings = 0;
    for (std::int32_t c : ref.up) crossings += c;
    EXPECT_GT(crossings, 0);
    for (CpuArch arch : {CpuArch::sse2, CpuArch::avx2, CpuArch::avx512}) {
      if (!cpu_arch_available(arch)) continue;
      SCOPED_TRACE(testing::Message() << "arch " << int(arch) << " n " << n);
      expect_equal(kernel(arch, x, n, ld, levels, 0), ref);
    }
  }
}

// A record in pieces (GroupStatisticsArgs::prev: the streamed in-situ path): pieces of 256 k rows
// and a ragged last piece give the one-call bits on every arch, with samples on a level at the
// piece boundaries (the pair that spans two pieces is counted once).
TEST(GroupStatistics, RecordInPiecesGivesTheSameBits) {
  const std::int64_t ld = G, n = 5 * 512 + 77;
  std::mt19937 rng(7);
  std::normal_distribution<float> normal(0.0f, 1.5f);
  const std::vector<float> levels = {0.0f, 0.5f, 1.0f, 3.0f};
  std::vector<float> x(std::size_t(n * ld));
  for (float& v : x) v = normal(rng);
  for (std::int64_t k : {511, 512, 1024, 1535, 1536})
    for (int g = 0; g < G; ++g) x[std::size_t(k * ld + g)] = (g % 2 ? -1.0f : 1.0f) * levels[std::size_t(g % 4)];
  const Reference ref = reference(x, n, ld, levels, 0);
  for (CpuArch arch : {CpuArch::sse2, CpuArch::avx2, CpuArch::avx512}) {
    if (!cpu_arch_available(arch)) continue;
    for (std::int64_t piece : {256, 512, 1536}) {
      SCOPED_TRACE(testing::Message() << "arch " << int(arch) << " piece " << piece);
      Reference r;
      GroupStatisticsArgs a = args_into(r, x, n, ld, levels, 0);
      for (std::int64_t k0 = 0; k0 < n; k0 += piece) {
        a.base = x.data() + k0 * ld;
        a.n = std::min(piece, n - k0);
        a.prev = k0 ? x.data() + (k0 - 1) * ld : nullptr;
        group_statistics(arch, a);
      }
      expect_equal(r, ref);
    }
  }
}

// A test that can fail: the crossings at 0 of a record that alternates sign every sample are n - 1
// transitions, half up and half down; a kernel that compared with > instead of >= or dropped the
// last pair of a tile would miss some.
TEST(GroupStatistics, AlternatingRecordCountsEveryCrossing) {
  const std::int64_t n = 256 * 3 + 1, ld = G;
  std::vector<float> x(std::size_t(n * ld));
  for (std::int64_t k = 0; k < n; ++k)
    for (int g = 0; g < G; ++g) x[std::size_t(k * ld + g)] = (k + g) % 2 ? 1.0f : -1.0f;
  for (CpuArch arch : {CpuArch::sse2, CpuArch::avx2, CpuArch::avx512}) {
    if (!cpu_arch_available(arch)) continue;
    const Reference r = kernel(arch, x, n, ld, {0.0f}, 0);
    for (int g = 0; g < G; ++g) {
      // 768 transitions: lanes starting at -1 go up first (384 up, 384 down), others down first.
      EXPECT_EQ(r.up[std::size_t(g)], 384) << g;
      EXPECT_EQ(r.down[std::size_t(g)], 384) << g;
      EXPECT_EQ(r.s2[g], double(n));
    }
  }
}

}  // namespace
