// Equal-power segmentation of a spectrum for the sum-of-sinusoids generator (Beal 1993, Eqs. 9-14):
// segment boundaries from the inverse of F(Omega), each segment holding the fraction f of the power,
// centroidal frequencies (power-weighted mean Omega), one amplitude A = sqrt(2 f P) for all terms.
#pragma once
#include <limits>
#include <string_view>
#include <vector>

#include "gustmc/name_table.hpp"
#include "gustmc/spectrum.hpp"

namespace gustmc {

/// What happens to the top segment, whose centroid is unbounded (Beal Eqs. 13-14):
enum class TailPolicy {
  drop_last,     ///< paper default: discard the last segment (fraction f of the power is lost)
  upper_bound,   ///< segment [0, omega_max] only (paper's "arbitrarily large upper bound")
  psd_fraction,  ///< cutoff where Phi falls to psd_fraction of its peak (Ref. 4 of Beal: 4 %)
};
inline constexpr NameTable<TailPolicy, 3> tail_policy_names{{{TailPolicy::drop_last, "drop-last"},
                                                            {TailPolicy::upper_bound, "upper-bound"},
                                                            {TailPolicy::psd_fraction, "psd-fraction"}}};
std::string_view tail_policy_name(TailPolicy p) noexcept;  // "drop-last", "upper-bound", "psd-fraction"
TailPolicy parse_tail_policy(std::string_view s, std::string_view field = "generator.tail_policy");

struct SegmentationOptions {
  double fraction = 0.01;  ///< f: power fraction per segment; 1/f must be an integer (2 ... 10^6)
  TailPolicy tail = TailPolicy::drop_last;
  double omega_max_rad_per_ft = std::numeric_limits<double>::quiet_NaN();  ///< for upper_bound
  double psd_fraction = 0.04;  ///< for psd_fraction: cutoff at Phi = psd_fraction * max Phi
  /// Scale A so that the retained terms carry the full variance (K A^2 / 2 = sigma^2).
  bool rescale_to_full_variance = false;
};

struct Segment {
  double omega_lo;        ///< rad/ft
  double omega_hi;        ///< rad/ft
  double omega_centroid;  ///< rad/ft, power-weighted mean of Omega over the segment
  double power;           ///< int Phi over the segment, (unit)^2
};

struct Segmentation {
  Component component;
  SegmentationOptions options;
  std::vector<Segment> segments;  ///< retained terms, increasing frequency
  double amplitude;               ///< A of every term (Eqs. 9-10), in the component's unit
  double total_power;             ///< variance of the spectrum
  double segmented_power;         ///< power of the band that was split (F(omega_end))
  double retained_power;          ///< sum of the retained segment powers
  double omega_end;               ///< upper end of the split band (rad/ft; +inf for drop_last)
  /// Variance of the generated signal: K A^2 / 2.
  double generated_variance() const {
    return 0.5 * static_cast<double>(segments.size()) * amplitude * amplitude;
  }
  std::size_t terms() const noexcept { return segments.size(); }
};

/// The number of terms K a segmentation with `options` keeps: 1/f segments, less the dropped top
/// one with drop_last (Beal Eq. 9). Throws Error(invalid_input) for a fraction out of range.
int retained_term_count(const SegmentationOptions& options);

/// Closed-form segmentation (boundaries from the inverse cumulative power, centroids from the first
/// moment). Throws Error(invalid_input) naming the option at fault.
Segmentation equal_power_segmentation(const ComponentSpectrum& spectrum,
                                      const SegmentationOptions& options = {});

/// Beal's own numerical procedure: trapezoid integration of Phi on a grid of step d_omega up to
/// omega_end, linear interpolation of the frequency at each multiple of f of the total (analytic)
/// power, trapezoidal centroid of each segment; last segment dropped. For comparison in tests.
Segmentation beal_numerical_segmentation(const ComponentSpectrum& spectrum, double fraction,
                                         double d_omega, double omega_end);

}  // namespace gustmc
