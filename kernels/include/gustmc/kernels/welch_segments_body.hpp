// Welch periodogram sums of one record (Welch 1967; the in-situ PSD of the analysis), split for a
// batched FFT done elsewhere (cuFFT R2C on the device, any FFT in the CPU tests): gather the
// Hann-windowed, 50 %-overlapping segments, transform, then sum |X_k|^2 over the record's segments.
// The definitions are those of WelchPsd::block_sums (engine/src/welch_psd.cpp), so a record's sums
// equal the CPU's up to the FFT's own rounding:
//   segment s starts at sample s (N/2); there are floor((n - N) / (N/2)) + 1 of them (n >= N);
//   windowed sample j = w_j x_{start + j} with w_j = float(0.5 (1 - cos(2 pi j / N))), multiplied
//   in float (the CPU multiplies float by float too);
//   bins[k] = sum over segments, in order, of re^2 + im^2 in double (re, im the float FFT output),
//   k = 0 ... N/2, unnormalized (WelchPsd::psd scales by dx / (2 pi sum w^2 segments)).
// No containers, no exceptions: one CUDA thread per element (gather) or per (record, bin) (sums).
#pragma once
#include <cstdint>

#include "gustmc/kernels/config.hpp"

namespace gustmc::kernels {

/// Segments of length `segment` (even) in a record of n samples: the CPU's `start + N <= n` loop.
GUSTMC_HD inline std::int64_t welch_segment_count(std::int64_t n, std::int64_t segment) {
  return n >= segment && segment >= 2 ? (n - segment) / (segment / 2) + 1 : 0;
}

/// Windowed sample j of segment s of the record x[k * stride]; `window` holds the N float weights.
template <class T>
GUSTMC_HD inline float welch_windowed_sample(const T* x, std::int64_t stride, const float* window,
                                             std::int64_t segment, std::int64_t s, std::int64_t j) {
  const std::int64_t k = s * (segment / 2) + j;
  return window[j] * static_cast<float>(x[k * stride]);
}

/// All segments of one record, segment after segment: out[s * segment + j] (the layout of a batched
/// contiguous R2C transform of `segments` inputs).
template <class T>
GUSTMC_HD inline void welch_gather_record(const T* x, std::int64_t stride, const float* window,
                                          std::int64_t segment, std::int64_t segments, float* out) {
  for (std::int64_t s = 0; s < segments; ++s)
    for (std::int64_t j = 0; j < segment; ++j)
      out[s * segment + j] = welch_windowed_sample(x, stride, window, segment, s, j);
}

/// Sum over the record's segments of |X_k|^2 for bin k: `spectra` holds the R2C outputs of the
/// record's segments one after the other, `bins_per_segment` = N/2 + 1 complex values each,
/// interleaved (re, im) floats (cufftComplex, fftwf_complex).
GUSTMC_HD inline double welch_bin_sum(const float* spectra, std::int64_t segments,
                                      std::int64_t bins_per_segment, std::int64_t k) {
  double acc = 0.0;
  for (std::int64_t s = 0; s < segments; ++s) {
    const float* z = spectra + 2 * (s * bins_per_segment + k);
    const double re = z[0], im = z[1];
    acc += re * re + im * im;
  }
  return acc;
}

/// Bound on the relative 2-norm error of a float radix-2 FFT of length N (Higham, "Accuracy and
/// Stability of Numerical Algorithms", 2nd ed., Thm. 24.2): ||X^ - X|| <= eps ||X|| with
/// eps = log2(N) eta / (1 - log2(N) eta), eta = mu + gamma_4 (sqrt 2 + mu), mu = u (twiddles correctly
/// rounded), gamma_4 = 4u / (1 - 4u), u = 2^-24. N = 1024: eps = 4.0e-6. Two float FFTs (FFTW on the
/// CPU, cuFFT on the device) of the same windowed segments then differ by ||D_s|| <= 2 eps ||X_s||,
/// and by Cauchy-Schwarz over the segments one record's bin sums b, b' differ by at most
///   |b_k - b'_k| <= 2 eps sqrt(E) (sqrt(b_k) + sqrt(b'_k)),
///   E = sum_s ||X_s||^2 = b_0 + b_{N/2} + 2 sum_{0<k<N/2} b_k  (Parseval for a real input),
/// and the same holds for sums over records (E and b summed), hence for the ensemble PSD with
/// E = sum_k psd_k and the factor sqrt(2) on interior bins (psd = 2 norm b there, norm b at the edges).
GUSTMC_HD inline double welch_float_fft_error(std::int64_t segment) {
  double log2n = 0;
  for (std::int64_t m = 1; m < segment; m *= 2) log2n += 1;
  const double u = 1.0 / 16777216.0;  // 2^-24
  const double gamma4 = 4 * u / (1 - 4 * u);
  const double eta = u + gamma4 * (1.4142135623730951 + u);
  return log2n * eta / (1 - log2n * eta);
}

}  // namespace gustmc::kernels
