// MIL-F-8785C §3.7.2 / MIL-HDBK-1797 scale lengths and intensities at points checked by hand
// (values computed independently with Python from the spec formulas).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "gustmc/error.hpp"
#include "gustmc/mil_spec.hpp"
#include "gustmc/units.hpp"

using namespace gustmc;

namespace {

TurbulenceInput low(double h, double w20_kt, SpecForm spec = SpecForm::mil_f_8785c) {
  TurbulenceInput in;
  in.model = Model::dryden;
  in.spec = spec;
  in.altitude_ft = h;
  in.w20_kt = w20_kt;
  return in;
}

TurbulenceInput high(double h, double probability, Model model = Model::von_karman,
                     SpecForm spec = SpecForm::mil_f_8785c) {
  TurbulenceInput in;
  in.model = model;
  in.spec = spec;
  in.altitude_ft = h;
  in.probability = probability;
  return in;
}

// Expects Error(invalid_input) whose message names `field` and contains `fragment`.
template <class F>
void expect_rejected(F f, const std::string& field, const std::string& fragment) {
  try {
    f();
    FAIL() << "accepted; expected rejection of " << field;
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::invalid_input);
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(MilSpec, LowAltitudeExponents) {
  // h = 500 ft: k = 0.177 + 0.000823 h = 0.5885; L_u = h / k^1.2, sigma_u / sigma_w = k^-0.4.
  const auto p = turbulence_parameters(low(500.0, 30.0));
  EXPECT_EQ(p.regime, AltitudeRegime::low);
  EXPECT_NEAR(p.L_u_ft, 944.6572102018667, 1e-9);
  EXPECT_NEAR(p.L_v_ft, 944.6572102018667, 1e-9);
  EXPECT_DOUBLE_EQ(p.L_w_ft, 500.0);
  const double sigma_w = 0.1 * 30.0 * 1852.0 / 3600.0 / 0.3048;  // 0.1 W20, W20 = 30 kt in ft/s
  EXPECT_NEAR(p.sigma_w_fps, sigma_w, 1e-12);
  EXPECT_NEAR(p.sigma_u_fps / p.sigma_w_fps, 1.2362360761426627, 1e-13);
  EXPECT_NEAR(p.sigma_v_fps / p.sigma_w_fps, 1.2362360761426627, 1e-13);
  // h = 200 ft distinguishes exponent 0.4 from the 1.2 seen in public code (3.63 vs 1.54).
  const auto q = turbulence_parameters(low(200.0, 15.0));
  EXPECT_NEAR(q.sigma_u_fps / q.sigma_w_fps, 1.5367133182492712, 1e-13);
  EXPECT_NEAR(q.L_u_ft, 725.7859575391374, 1e-9);
}

TEST(MilSpec, TenFootClamp) {
  const auto at10 = turbulence_parameters(low(10.0, 30.0));
  for (double h : {0.0, 3.0, 9.99}) {
    const auto p = turbulence_parameters(low(h, 30.0));
    EXPECT_DOUBLE_EQ(p.L_w_ft, 10.0) << h;
    EXPECT_DOUBLE_EQ(p.L_u_ft, at10.L_u_ft) << h;
    EXPECT_DOUBLE_EQ(p.sigma_u_fps, at10.sigma_u_fps) << h;
    EXPECT_DOUBLE_EQ(p.altitude_ft, h) << "the input altitude is reported unclamped";
  }
  EXPECT_GT(turbulence_parameters(low(11.0, 30.0)).L_w_ft, 10.0);
}

TEST(MilSpec, TableInterpolation) {
  // 1e-3 (moderate): 3750 ft -> 10.6, 7500 ft -> 10.1; 5000 ft is 1/3 of the way.
  EXPECT_NEAR(high_altitude_sigma_fps(1e-3, 5000.0), 10.6 - 0.5 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(high_altitude_sigma_fps(1e-5, 15000.0), 22.1);
  EXPECT_NEAR(high_altitude_sigma_fps(1e-6, 30000.0), 0.5 * (31.0 + 25.2), 1e-12);
  EXPECT_NEAR(high_altitude_sigma_fps(2e-1, 2000.0), 2.2 + 0.125 * (1.5 - 2.2), 1e-12);
  const auto p = turbulence_parameters(high(5000.0, 1e-3));
  EXPECT_EQ(p.regime, AltitudeRegime::medium_high);
  EXPECT_NEAR(p.sigma_u_fps, 10.6 - 0.5 / 3.0, 1e-12);
  EXPECT_EQ(p.sigma_u_fps, p.sigma_w_fps);  // isotropic above 2000 ft
  EXPECT_EQ(p.L_u_ft, 2500.0);               // von Karman
  EXPECT_EQ(turbulence_parameters(high(5000.0, 1e-3, Model::dryden)).L_w_ft, 1750.0);
}

TEST(MilSpec, Transition1500ft) {
  TurbulenceInput in = high(1500.0, 1e-3, Model::von_karman);
  in.w20_kt = 30.0;
  const auto p = turbulence_parameters(in);
  EXPECT_EQ(p.regime, AltitudeRegime::transition);
  // Halfway between the low-altitude values at 1000 ft (k = 1: L = 1000 ft, sigma_u = sigma_w =
  // 0.1 W20) and the medium/high-altitude values at 2000 ft (L = 2500 ft, sigma = 9.725 ft/s).
  const double s_low = 0.1 * 30.0 * 1852.0 / 3600.0 / 0.3048;
  const double s_high = 9.6 + 0.125 * (10.6 - 9.6);
  EXPECT_NEAR(p.sigma_w_fps, 0.5 * (s_low + s_high), 1e-12);
  EXPECT_NEAR(p.sigma_u_fps, 0.5 * (s_low + s_high), 1e-12);
  EXPECT_NEAR(p.L_u_ft, 1750.0, 1e-9);
  EXPECT_NEAR(p.L_w_ft, 1750.0, 1e-9);
  // With the probability alone, 1e-3 (moderate) maps to W20 = 30 kt at the low end.
  const auto q = turbulence_parameters(high(1500.0, 1e-3, Model::von_karman));
  EXPECT_NEAR(q.sigma_w_fps, p.sigma_w_fps, 1e-12);
}

TEST(MilSpec, Hdbk1797HalfScales) {
  const auto a = turbulence_parameters(high(5000.0, 1e-3, Model::von_karman, SpecForm::mil_hdbk_1797));
  EXPECT_EQ(a.L_u_ft, 2500.0);
  EXPECT_EQ(a.L_v_ft, 1250.0);
  EXPECT_EQ(a.L_w_ft, 1250.0);
  EXPECT_EQ(a.L_v_8785c_ft(), 2500.0);  // the same physical spectrum in the 8785C form
  const auto d = turbulence_parameters(high(5000.0, 1e-3, Model::dryden, SpecForm::mil_hdbk_1797));
  EXPECT_EQ(d.L_w_ft, 875.0);
  const auto l = turbulence_parameters(low(500.0, 30.0, SpecForm::mil_hdbk_1797));
  EXPECT_DOUBLE_EQ(l.L_w_ft, 250.0);  // 2 L_w = h
  EXPECT_NEAR(l.L_v_ft, 944.6572102018667 / 2, 1e-9);  // L_u = 2 L_v
  EXPECT_NEAR(l.L_u_ft, 944.6572102018667, 1e-9);
}

TEST(MilSpec, VonKarmanConstant) {
  EXPECT_EQ(von_karman_a_over_L(VonKarmanConstant::spec_1339), 1.339);
  const double exact = std::tgamma(1.0 / 3.0) / (std::sqrt(M_PI) * std::tgamma(5.0 / 6.0));
  EXPECT_NEAR(von_karman_a_over_L(VonKarmanConstant::exact), exact, 1e-15);
  EXPECT_NEAR(exact, 1.3389852790652803, 1e-15);
}

TEST(MilSpec, RejectsBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expect_rejected([&] { turbulence_parameters(low(-1.0, 30.0)); }, "turbulence.altitude_ft",
                  "[0, 80000] ft");
  expect_rejected([&] { turbulence_parameters(low(nan, 30.0)); }, "turbulence.altitude_ft",
                  "not a finite number");
  expect_rejected([&] { turbulence_parameters(high(90000.0, 1e-3)); }, "turbulence.altitude_ft",
                  "[0, 80000] ft");
  auto in = high(5000.0, 1e-3);
  in.airspeed_fps = 0.0;
  expect_rejected([&] { turbulence_parameters(in); }, "turbulence.airspeed_fps", "(0, 10^4] ft/s");
  in.airspeed_fps = 1e300;  // finite, but the loads model built from V would overflow
  expect_rejected([&] { turbulence_parameters(in); }, "turbulence.airspeed_fps", "(0, 10^4] ft/s");
  in.airspeed_fps = 1e4;
  EXPECT_NO_THROW(turbulence_parameters(in));
  in = high(5000.0, 1e-3);
  in.airspeed_fps = nan;
  expect_rejected([&] { turbulence_parameters(in); }, "turbulence.airspeed_fps", "finite");
  in = high(5000.0, 1e-3);
  in.wingspan_ft = -3;
  expect_rejected([&] { turbulence_parameters(in); }, "turbulence.wingspan_ft", "(0, inf) ft");
  expect_rejected([&] { turbulence_parameters(high(5000.0, 5e-3)); }, "turbulence.probability",
                  "allowed: 2e-1, 1e-1, 1e-2 light, 1e-3 moderate");
  expect_rejected([&] { turbulence_parameters(high(20000.0, 1e-1)); }, "turbulence.probability",
                  "sigma = 0");
  in = high(5000.0, 1e-3);
  in.probability.reset();
  expect_rejected([&] { turbulence_parameters(in); }, "turbulence", "no intensity");
  in.w20_kt = 30.0;
  expect_rejected([&] { turbulence_parameters(in); }, "turbulence.probability",
                  "required above 1000 ft");
  in = high(500.0, 1e-4);  // 1e-4 has no low-altitude W20 equivalent
  expect_rejected([&] { turbulence_parameters(in); }, "turbulence.w20_kt", "required below 2000 ft");
  in = high(5000.0, 1e-3);
  in.sigma_fps = 5.0;
  expect_rejected([&] { turbulence_parameters(in); }, "turbulence.sigma_fps", "not both");
  in.probability.reset();
  in.sigma_fps = 0.0;
  expect_rejected([&] { turbulence_parameters(in); }, "turbulence.sigma_fps", "(0, inf) ft/s");
  expect_rejected([&] { turbulence_parameters(low(500.0, -2.0)); }, "turbulence.w20_kt", "(0, inf) kt");
  expect_rejected([&] { parse_model("karman"); }, "turbulence.model", "allowed: dryden, von-karman");
  expect_rejected([&] { parse_spec("1797B"); }, "turbulence.spec", "allowed: mil-f-8785c, mil-hdbk-1797");
}

TEST(MilSpec, DirectSigma) {
  TurbulenceInput in;
  in.altitude_ft = 500.0;
  in.sigma_fps = 4.0;
  const auto p = turbulence_parameters(in);
  EXPECT_EQ(p.sigma_w_fps, 4.0);
  EXPECT_NEAR(p.sigma_u_fps, 4.0 * 1.2362360761426627, 1e-12);  // the spec's low-altitude ratio
  in.altitude_ft = 5000.0;
  const auto q = turbulence_parameters(in);
  EXPECT_EQ(q.sigma_u_fps, 4.0);
  EXPECT_EQ(q.sigma_v_fps, 4.0);
}

TEST(Units, Conversions) {
  EXPECT_DOUBLE_EQ(units::ft_from_m(0.3048), 1.0);
  EXPECT_NEAR(units::fps_from_kt(1.0), 1.6878098571011957, 1e-15);
  EXPECT_NEAR(units::fps_from_mps(1.0), 3.280839895013123, 1e-15);
}
