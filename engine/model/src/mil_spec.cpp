// MIL-F-8785C §3.7.2 / MIL-HDBK-1797 scale lengths and intensities.
#include "gustmc/mil_spec.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "gustmc/error.hpp"
#include "gustmc/units.hpp"

namespace gustmc {
namespace {

// MIL-F-8785C Fig. 7 "Turbulence intensities - medium/high altitude" (same table in MIL-HDBK-1797
// Fig. 266, the MATLAB Aerospace Blockset and JSBSim FGWinds): sigma [ft/s] vs altitude [ft].
constexpr std::array<double, 12> table_altitude_ft{500,   1750,  3750,  7500,  15000, 25000,
                                                   35000, 45000, 55000, 65000, 75000, 80000};
constexpr std::array<std::array<double, 12>, 7> table_sigma_fps{{
    {3.2, 2.2, 1.5, 0, 0, 0, 0, 0, 0, 0, 0, 0},                           // 2e-1
    {4.2, 3.6, 3.3, 1.6, 0, 0, 0, 0, 0, 0, 0, 0},                         // 1e-1
    {6.6, 6.9, 7.4, 6.7, 4.6, 2.7, 0.4, 0, 0, 0, 0, 0},                   // 1e-2 light
    {8.6, 9.6, 10.6, 10.1, 8.0, 6.6, 5.0, 4.2, 2.7, 0, 0, 0},             // 1e-3 moderate
    {11.8, 13.0, 16.0, 15.1, 11.6, 9.7, 8.1, 8.2, 7.9, 4.9, 3.2, 2.1},    // 1e-4
    {15.6, 17.6, 23.0, 23.6, 22.1, 20.0, 16.0, 15.1, 12.1, 7.9, 6.2, 5.1},  // 1e-5 severe
    {18.7, 21.5, 28.4, 30.2, 30.7, 31.0, 25.2, 23.1, 17.5, 10.7, 8.4, 7.2},  // 1e-6
}};

constexpr double low_altitude_max_ft = 1000.0;   // MIL-F-8785C §3.7.2.3: h < 1000 ft
constexpr double high_altitude_min_ft = 2000.0;  // MIL-F-8785C §3.7.2.2: h > 2000 ft
constexpr double low_altitude_clamp_ft = 10.0;   // the spec's formulas are used down to 10 ft
constexpr double max_altitude_ft = 80000.0;      // end of Fig. 7

int probability_row(double probability, const std::string& field) {
  for (std::size_t i = 0; i < exceedance_probabilities.size(); ++i)
    if (std::abs(probability - exceedance_probabilities[i]) <= 1e-9 * exceedance_probabilities[i])
      return static_cast<int>(i);
  throw Error(Errc::invalid_input, field,
              format_number(probability) +
                  " is not a MIL-F-8785C exceedance level (allowed: 2e-1, 1e-1, 1e-2 light, "
                  "1e-3 moderate, 1e-4, 1e-5 severe, 1e-6)");
}

struct SigmaL {
  double su, sv, sw, Lu, Lv, Lw;
};

// MIL-F-8785C §3.7.2.3 low altitude (h clamped at 10 ft):
//   L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2, sigma_w = 0.1 W20,
//   sigma_u / sigma_w = sigma_v / sigma_w = 1 / (0.177 + 0.000823 h)^0.4.
// MIL-HDBK-1797 4.9.3 writes the same with half scales: 2 L_w = h, L_u = 2 L_v.
SigmaL low_altitude(double h_ft, double sigma_w, SpecForm spec) {
  const double h = std::max(h_ft, low_altitude_clamp_ft);
  const double k = 0.177 + 0.000823 * h;
  const double Lu = h / std::pow(k, 1.2);
  const double ratio = 1.0 / std::pow(k, 0.4);
  const double half = spec == SpecForm::mil_hdbk_1797 ? 0.5 : 1.0;
  return {ratio * sigma_w, ratio * sigma_w, sigma_w, Lu, half * Lu, half * h};
}

// MIL-F-8785C §3.7.2.2 medium/high altitude: isotropic, L = 1750 ft (Dryden), 2500 ft (von Karman);
// MIL-HDBK-1797: L_v = L_w = L_u / 2.
SigmaL high_altitude(double sigma, Model model, SpecForm spec) {
  const double L = model == Model::dryden ? 1750.0 : 2500.0;
  const double half = spec == SpecForm::mil_hdbk_1797 ? 0.5 : 1.0;
  return {sigma, sigma, sigma, L, half * L, half * L};
}

void check_finite(double x, const std::string& field) {
  if (!std::isfinite(x))
    throw Error(Errc::invalid_input, field, format_number(x) + " is not a finite number");
}

}  // namespace

std::string_view model_name(Model m) noexcept { return name_of(model_names, m); }
std::string_view spec_name(SpecForm s) noexcept { return name_of(spec_names, s); }
std::string_view regime_name(AltitudeRegime r) noexcept { return name_of(regime_names, r); }

Model parse_model(std::string_view s, std::string_view field) {
  return parse_name(model_names, s, field, "model");
}

SpecForm parse_spec(std::string_view s, std::string_view field) {
  return parse_name(spec_names, s, field, "spec");
}

double von_karman_a_over_L(VonKarmanConstant c) noexcept {
  // Exact: Gamma(1/3) / (sqrt(pi) Gamma(5/6)) = 1.3389853, for which int Phi = sigma^2 (Beal
  // Eqs. 1-3 are written with MIL-F-8785C's rounded 1.339).
  static const double exact = std::tgamma(1.0 / 3.0) / (std::sqrt(std::numbers::pi) * std::tgamma(5.0 / 6.0));
  return c == VonKarmanConstant::spec_1339 ? 1.339 : exact;
}

std::optional<double> w20_kt_for_probability(double probability) noexcept {
  // MIL-F-8785C §3.7.2.3: W20 = 15 kt light, 30 kt moderate, 45 kt severe.
  if (std::abs(probability - 1e-2) < 1e-11) return 15.0;
  if (std::abs(probability - 1e-3) < 1e-12) return 30.0;
  if (std::abs(probability - 1e-5) < 1e-14) return 45.0;
  return std::nullopt;
}

double high_altitude_sigma_fps(double probability, double altitude_ft) {
  const int row = probability_row(probability, "turbulence.probability");
  check_finite(altitude_ft, "turbulence.altitude_ft");
  require(altitude_ft >= table_altitude_ft.front() && altitude_ft <= max_altitude_ft,
          "turbulence.altitude_ft", altitude_ft,
          "[500, 80000] ft, the range of the MIL-F-8785C Fig. 7 intensity table");
  const auto& s = table_sigma_fps[row];
  std::size_t j = 1;
  while (j + 1 < table_altitude_ft.size() && altitude_ft > table_altitude_ft[j]) ++j;
  const double t = (altitude_ft - table_altitude_ft[j - 1]) /
                   (table_altitude_ft[j] - table_altitude_ft[j - 1]);
  return s[j - 1] + t * (s[j] - s[j - 1]);
}

TurbulenceParameters turbulence_parameters(const TurbulenceInput& in) {
  check_finite(in.altitude_ft, "turbulence.altitude_ft");
  check_finite(in.airspeed_fps, "turbulence.airspeed_fps");
  check_finite(in.wingspan_ft, "turbulence.wingspan_ft");
  require(in.altitude_ft >= 0.0 && in.altitude_ft <= max_altitude_ft, "turbulence.altitude_ft",
          in.altitude_ft, "[0, 80000] ft (height above ground level)");
  // An upper bound far above any aircraft (10^4 ft/s is about Mach 9 at sea level): larger values
  // only overflow the loads model built from V (its state matrix scales with V / c).
  require(in.airspeed_fps > 0.0 && in.airspeed_fps <= 1e4, "turbulence.airspeed_fps",
          in.airspeed_fps, "(0, 10^4] ft/s (true airspeed)");
  require(in.wingspan_ft > 0.0, "turbulence.wingspan_ft", in.wingspan_ft, "(0, inf) ft");

  const double h = in.altitude_ft;
  const AltitudeRegime regime = h < low_altitude_max_ft     ? AltitudeRegime::low
                                : h > high_altitude_min_ft ? AltitudeRegime::medium_high
                                                           : AltitudeRegime::transition;
  if (in.sigma_fps) {
    check_finite(*in.sigma_fps, "turbulence.sigma_fps");
    require(*in.sigma_fps > 0.0, "turbulence.sigma_fps", *in.sigma_fps, "(0, inf) ft/s");
    if (in.w20_kt || in.probability)
      throw Error(Errc::invalid_input, "turbulence.sigma_fps",
                  "give either sigma or W20/probability, not both");
  } else if (!in.w20_kt && !in.probability) {
    throw Error(Errc::invalid_input, "turbulence",
                "no intensity: set one of sigma_fps, w20_kt (below 2000 ft) or probability "
                "(above 1000 ft)");
  }
  if (in.w20_kt) {
    check_finite(*in.w20_kt, "turbulence.w20_kt");
    require(*in.w20_kt > 0.0, "turbulence.w20_kt", *in.w20_kt, "(0, inf) kt");
  }
  if (in.probability) probability_row(*in.probability, "turbulence.probability");

  // Low-altitude sigma_w = 0.1 W20 (MIL-F-8785C §3.7.2.3), from W20 or the probability level.
  auto low_sigma_w = [&]() -> double {
    if (in.sigma_fps) return *in.sigma_fps;
    if (in.w20_kt) return 0.1 * units::fps_from_kt(*in.w20_kt);
    if (auto w20 = w20_kt_for_probability(*in.probability)) return 0.1 * units::fps_from_kt(*w20);
    throw Error(Errc::invalid_input, "turbulence.w20_kt",
                "required below 2000 ft for probability " + format_number(*in.probability) +
                    " (only 1e-2, 1e-3, 1e-5 map to W20 = 15, 30, 45 kt)");
  };
  auto high_sigma = [&](double at_ft) -> double {
    if (in.sigma_fps) return *in.sigma_fps;
    if (!in.probability)
      throw Error(Errc::invalid_input, "turbulence.probability",
                  "required above 1000 ft (MIL-F-8785C medium/high-altitude intensity)");
    return high_altitude_sigma_fps(*in.probability, at_ft);
  };

  SigmaL s{};
  if (regime == AltitudeRegime::low) {
    s = low_altitude(h, low_sigma_w(), in.spec);
  } else if (regime == AltitudeRegime::medium_high) {
    s = high_altitude(high_sigma(h), in.model, in.spec);
  } else {
    // 1000 <= h <= 2000 ft: linear in h between the low-altitude values at 1000 ft and the
    // medium/high-altitude values at 2000 ft (MIL-F-8785C Figs. 10-11 show the straight line).
    const SigmaL lo = low_altitude(low_altitude_max_ft, low_sigma_w(), in.spec);
    const SigmaL hi = high_altitude(high_sigma(high_altitude_min_ft), in.model, in.spec);
    const double t = (h - low_altitude_max_ft) / (high_altitude_min_ft - low_altitude_max_ft);
    auto mix = [t](double a, double b) { return a + t * (b - a); };
    s = {mix(lo.su, hi.su), mix(lo.sv, hi.sv), mix(lo.sw, hi.sw),
         mix(lo.Lu, hi.Lu), mix(lo.Lv, hi.Lv), mix(lo.Lw, hi.Lw)};
  }
  if (!(s.sw > 0.0))
    throw Error(Errc::invalid_input, "turbulence.probability",
                "MIL-F-8785C Fig. 7 gives sigma = 0 at " + format_number(h) + " ft for level " +
                    format_number(in.probability.value_or(0)) +
                    ": no turbulence to generate (choose a rarer level or a lower altitude)");
  return {in.model, in.spec, regime, h, in.airspeed_fps, in.wingspan_ft, s.su, s.sv, s.sw,
          s.Lu, s.Lv, s.Lw, in.vk_constant};
}

}  // namespace gustmc
