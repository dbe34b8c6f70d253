// Equal-power segmentation (Beal 1993, Eqs. 9-14 and the three tail policies that follow them).
#include "gustmc/equal_power_segmentation.hpp"

#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <string>

#include "gustmc/error.hpp"

namespace gustmc {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

int segment_count(double f) {
  require(std::isfinite(f) && f > 0 && f <= 0.5, "generator.fraction", f,
          "(0, 0.5] with 1/f an integer (f = 0.01: Beal's 1 % segments)");
  const double n = std::round(1.0 / f);
  require(std::abs(n * f - 1.0) < 1e-9, "generator.fraction", f,
          "values with 1/f an integer (e.g. 0.01, 0.001, 1/99)");
  require(n <= 1e6, "generator.fraction", f, "[1e-6, 0.5]");
  return static_cast<int>(n);
}

// Power between the boundaries, accurate in both tails: F(hi) - F(lo), or the difference of the
// upper tails var - F when both are in the upper half.
double band_power(const ComponentSpectrum& s, double lo, double hi) {
  return s.cumulative(hi) - s.cumulative(lo);
}

}  // namespace

std::string_view tail_policy_name(TailPolicy p) noexcept { return name_of(tail_policy_names, p); }

TailPolicy parse_tail_policy(std::string_view s, std::string_view field) {
  return parse_name(tail_policy_names, s, field, "tail policy");
}

int retained_term_count(const SegmentationOptions& options) {
  return segment_count(options.fraction) - (options.tail == TailPolicy::drop_last ? 1 : 0);
}

Segmentation equal_power_segmentation(const ComponentSpectrum& spectrum,
                                      const SegmentationOptions& opt) {
  const int n = segment_count(opt.fraction);
  const double total = spectrum.variance();

  double omega_end = inf;
  double band = total;
  const int retained = retained_term_count(opt);
  switch (opt.tail) {
    case TailPolicy::drop_last:
      break;
    case TailPolicy::upper_bound:
      require(std::isfinite(opt.omega_max_rad_per_ft) && opt.omega_max_rad_per_ft > 0,
              "generator.omega_max_rad_per_ft", opt.omega_max_rad_per_ft,
              "(0, inf) rad/ft (required by tail policy upper-bound)");
      omega_end = opt.omega_max_rad_per_ft;
      band = spectrum.cumulative(omega_end);
      break;
    case TailPolicy::psd_fraction: {
      require(std::isfinite(opt.psd_fraction) && opt.psd_fraction > 0 && opt.psd_fraction < 1,
              "generator.psd_fraction", opt.psd_fraction, "(0, 1) (Beal's Ref. 4 used 0.04)");
      // Phi decreases monotonically above its peak: solve Phi(Omega) = fraction * peak there.
      const double w0 = spectrum.peak_omega();
      const double level = opt.psd_fraction * spectrum.peak_psd();
      double hi = std::max(w0, 1e-6 / spectrum.scale_length_ft()) * 2.0;
      while (spectrum.psd(hi) > level) hi *= 2.0;
      boost::uintmax_t iters = 200;
      auto r = boost::math::tools::toms748_solve(
          [&](double w) { return spectrum.psd(w) - level; }, w0, hi,
          boost::math::tools::eps_tolerance<double>(52), iters);
      omega_end = 0.5 * (r.first + r.second);
      band = spectrum.cumulative(omega_end);
      break;
    }
  }

  Segmentation out{};
  out.component = spectrum.component();
  out.options = opt;
  out.total_power = total;
  out.segmented_power = band;
  out.omega_end = omega_end;
  out.segments.reserve(retained);
  double lo = 0.0;
  for (int j = 1; j <= retained; ++j) {
    const double hi = j == n ? omega_end
                             : (opt.tail == TailPolicy::drop_last
                                    ? spectrum.inverse_cumulative(total * (double(j) / n))
                                    : spectrum.inverse_cumulative(band * (double(j) / n)));
    Segment seg{lo, hi, 0.0, band_power(spectrum, lo, hi)};
    seg.omega_centroid = spectrum.first_moment(lo, hi) / seg.power;
    out.segments.push_back(seg);
    out.retained_power += seg.power;
    lo = hi;
  }
  // Eqs. 9-10: A = sigma sqrt(2 f), each term carrying f of the split band's power.
  const double per_term = opt.rescale_to_full_variance ? total / retained : band / n;
  out.amplitude = std::sqrt(2.0 * per_term);
  return out;
}

Segmentation beal_numerical_segmentation(const ComponentSpectrum& spectrum, double fraction,
                                         double d_omega, double omega_end) {
  const int n = segment_count(fraction);
  require(std::isfinite(d_omega) && d_omega > 0, "d_omega", d_omega, "(0, inf) rad/ft");
  require(std::isfinite(omega_end) && omega_end > d_omega, "omega_end", omega_end,
          "(d_omega, inf) rad/ft");
  const double total = spectrum.variance();
  Segmentation out{};
  out.component = spectrum.component();
  out.options.fraction = fraction;
  out.total_power = total;
  out.segmented_power = total;
  out.omega_end = inf;

  // March the trapezoid rule; whenever the running area passes j f total, interpolate the boundary
  // linearly between the two grid frequencies and close segment j with trapezoidal moments.
  int j = 1;
  double w0 = 0.0, p0 = spectrum.psd(0.0), area = 0.0;
  double seg_lo = 0.0, seg_area = 0.0, seg_moment = 0.0;
  const long steps = static_cast<long>(std::ceil(omega_end / d_omega));
  for (long i = 1; i <= steps && j < n; ++i) {
    const double w1 = i * d_omega, p1 = spectrum.psd(w1);
    double a = 0.5 * (p0 + p1) * d_omega;
    double m = 0.5 * (w0 * p0 + w1 * p1) * d_omega;
    while (j < n && area + a >= total * j / n) {
      const double need = total * j / n - area;
      const double s = need / a;  // fraction of this step, linear interpolation
      const double wb = w0 + s * d_omega;
      const double pb = p0 + s * (p1 - p0);
      seg_area += 0.5 * (p0 + pb) * (wb - w0);
      seg_moment += 0.5 * (w0 * p0 + wb * pb) * (wb - w0);
      out.segments.push_back({seg_lo, wb, seg_moment / seg_area, seg_area});
      out.retained_power += seg_area;
      area += need;
      a -= need;
      w0 = wb;
      p0 = pb;
      m = 0.5 * (w0 * p0 + w1 * p1) * (w1 - w0);
      seg_lo = wb;
      seg_area = seg_moment = 0.0;
      ++j;
    }
    area += a;
    seg_area += a;
    seg_moment += m;
    w0 = w1;
    p0 = p1;
  }
  if (j < n)
    throw Error(Errc::invalid_input, "omega_end",
                format_number(omega_end) + " rad/ft holds less than " +
                    format_number(1.0 - 1.0 / n) + " of the power: raise it");
  out.amplitude = std::sqrt(2.0 * total / n);  // A = sigma sqrt(2 f)
  return out;
}

}  // namespace gustmc
