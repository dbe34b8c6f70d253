// Definition of GroupStatistics (only *_arch.cpp TUs include *_impl.hpp headers). Plain loops over
// the 16 lanes with fixed trip counts: the compiler vectorizes them with the TU's arch flags.
#pragma once
#include <algorithm>

#include "gustmc/kernels/group_statistics.hpp"

namespace gustmc::kernels {

template <class Arch>
void GroupStatistics::operator()(Arch, const GroupStatisticsArgs& a) const {
  constexpr int G = statistics_group;
  double s1[G] = {}, s2[G] = {}, s3[G] = {}, s4[G] = {};
  float mx[G], mn[G];
  for (int g = 0; g < G; ++g) mx[g] = mn[g] = a.base[g];
  for (int i = 0; i < a.n_levels; ++i)
    for (int g = 0; g < G; ++g) a.up[i * G + g] = a.down[i * G + g] = 0;
  for (std::int64_t k = 0; k < a.n; ++k) {
    const float* row = a.base + k * a.ld;
    for (int g = 0; g < G; ++g) {
      const double v = row[g], v2 = v * v;
      s1[g] += v;
      s2[g] += v2;
      s3[g] += v2 * v;
      s4[g] += v2 * v2;
      mx[g] = std::max(mx[g], row[g]);
      mn[g] = std::min(mn[g], row[g]);
    }
    if (k + 1 == a.n) break;
    const float* next = row + a.ld;
    for (int i = 0; i < a.n_levels; ++i) {
      const float y = a.levels[i];
      std::int32_t* u = a.up + i * G;
      std::int32_t* d = a.down + i * G;
      for (int g = 0; g < G; ++g) {
        const float p = row[g], q = next[g];
        u[g] += (p < y) & (q >= y);
        d[g] += (p > -y) & (q <= -y);
      }
    }
  }
  for (int g = 0; g < G; ++g) {
    a.s1[g] = s1[g], a.s2[g] = s2[g], a.s3[g] = s3[g], a.s4[g] = s4[g];
    a.max[g] = mx[g], a.min[g] = mn[g];
  }
  if (a.lagged) {
    for (std::int64_t l = 0; l < a.lags; ++l)
      for (int g = 0; g < G; ++g) a.lagged[l * G + g] = 0.0;
    for (std::int64_t k = 0; k < a.n; ++k) {
      const float* row = a.base + k * a.ld;
      const std::int64_t lmax = std::min(a.lags, a.n - k);
      for (std::int64_t l = 0; l < lmax; ++l) {
        const float* other = row + l * a.ld;
        double* acc = a.lagged + l * G;
        for (int g = 0; g < G; ++g) acc[g] += double(row[g]) * double(other[g]);
      }
    }
  }
}

}  // namespace gustmc::kernels
