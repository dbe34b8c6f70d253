// What the analysis compares each forming-filter method with: the process the method makes (its
// own discrete system; q, r by differences along the fuselage as differences of w, v), not the
// spec's, with the spec's sigma beside it. Closed-form oracles independent of the code under test.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "gustmc/channel_model.hpp"
#include "gustmc/generator_factory.hpp"
#include "gustmc/run_config.hpp"
#include "gustmc/spectrum.hpp"

namespace gustmc {
namespace {

RunConfig config(const std::string& model, const std::string& method, const std::string& rates,
                 double dx_ft = 4.0, double wingspan_ft = 0) {
  RunSettings s;
  if (wingspan_ft > 0) s.set("turbulence.wingspan_ft", wingspan_ft);
  s.set("turbulence.model", model);
  s.set("generator.method", method);
  s.set("generator.rate_method", rates);
  s.set("generator.vertical_tail_arm_ft", 40.0);
  s.set("generator.horizontal_tail_arm_ft", 30.0);
  s.set("run.dx_ft", dx_ft);
  s.set("run.length_ft", 4000.0 * dx_ft);
  return resolve_run_config(s);
}

std::map<std::string, ChannelModel> models(const RunConfig& c) {
  std::map<std::string, ChannelModel> out;
  for (ChannelModel& m : channel_models(describe_ensemble(c), std::nullopt)) out[m.name] = std::move(m);
  return out;
}

// dryden-exact samples the spec process exactly: its own model is the spec's at every lag.
TEST(MethodTargets, DrydenExactIsTheSpecProcessSampled) {
  const RunConfig c = config("dryden", "dryden-exact", "filter");
  const auto m = models(c);
  for (const char* name : {"u", "v", "w", "p", "q", "r"}) {
    const ChannelModel& ch = m.at(name);
    EXPECT_NEAR(ch.sigma_expected / ch.sigma_spec, 1.0, 1e-9) << name;
  }
  for (const char* name : {"u", "v", "w", "p"}) {
    const ChannelModel& ch = m.at(name);
    const Component comp = m.at(name).name == "u" ? Component::u
                           : ch.name == "v"       ? Component::v
                           : ch.name == "w"       ? Component::w
                                                  : Component::p;
    const ComponentSpectrum s = ComponentSpectrum::make(comp, c.parameters);
    if (ch.name == "u") {  // Rice's moments of Phi_u = sigma^2 (2L/pi) / (1 + (L Omega)^2) to pi/Dx
      const double L = c.parameters.L_u_8785c_ft(), sig2 = s.variance(), x = L * 3.141592653589793 / 4.0;
      EXPECT_NEAR(ch.m0_band, sig2 * 2 / 3.141592653589793 * std::atan(x), 1e-9 * sig2);
      EXPECT_NEAR(ch.m2_band, sig2 * 2 / (3.141592653589793 * L * L) * (x - std::atan(x)), 1e-7 * ch.m2_band);
    }
    for (int k : {0, 1, 10, 100, 437, 2000})
      EXPECT_NEAR(ch.autocorrelation(k * 4.0), s.autocorrelation(k * 4.0), 1e-9 * s.variance())
          << name << " lag " << k;
  }
}

// q and r by differences (Beal Eqs. 45-46): q = (w_s - w_{s-n}) / d, d = n Dx, of the exact Dryden w,
// so R_q(k) = (2 R_w(k) - R_w(k - n) - R_w(k + n)) / d^2 with R_w Dryden's closed form; the spec
// q is quite another process (sigma_hat / sigma_spec 2.6 at these arms).
TEST(MethodTargets, RatesByDifferencesAreDifferencesOfTheGust) {
  const RunConfig c = config("dryden", "dryden-exact", "differences");
  const auto m = models(c);
  const struct {
    const char* rate;
    Component gust;
    double arm_ft;
  } cases[] = {{"q", Component::w, 30.0}, {"r", Component::v, 40.0}};
  for (const auto& k : cases) {
    const ComponentSpectrum g = ComponentSpectrum::make(k.gust, c.parameters);
    const ChannelModel& ch = m.at(k.rate);
    const double d = std::round(k.arm_ft / 4.0) * 4.0;  // the arm to whole samples, n Dx (Eq. 45)
    auto R = [&](double lag_ft) {
      return (2 * g.autocorrelation(lag_ft) - g.autocorrelation(std::fabs(lag_ft - d)) -
              g.autocorrelation(lag_ft + d)) / (d * d);
    };
    EXPECT_NEAR(ch.sigma_expected, std::sqrt(2 * (g.variance() - g.autocorrelation(d))) / d,
                1e-9 * ch.sigma_expected) << k.rate;
    for (int lag : {1, 5, 7, 8, 20, 300})
      EXPECT_NEAR(ch.autocorrelation(lag * 4.0), R(lag * 4.0), 1e-9 * R(0)) << k.rate << " lag " << lag;
    EXPECT_NEAR(ch.rho1, R(4.0) / R(0.0), 1e-9);
    EXPECT_GT(ch.sigma_expected / ch.sigma_spec, 1.5) << k.rate;  // the spec q, r are much smaller
    // The sampled spectrum integrates to the variance.
    double sum = 0;
    const int n = 1 << 14;
    const double nyq = 3.141592653589793 / 4.0;
    for (int i = 0; i < n; ++i) sum += ch.psd((i + 0.5) * nyq / n) * nyq / n;
    EXPECT_NEAR(sum / (ch.sigma_expected * ch.sigma_expected), 1.0, 1e-3) << k.rate;
  }
}

// vk-rational: the rational filters' own variance, not von Karman's, which stays in sigma_spec.
TEST(MethodTargets, VkRationalIsComparedWithItsOwnFilters) {
  const RunConfig c = config("von-karman", "vk-rational", "filter");
  const auto m = models(c);
  for (const char* name : {"u", "v", "w", "p", "q", "r"}) {
    const ChannelModel& ch = m.at(name);
    // Von Karman's sigma beside it (MIL-F-8785C).
    EXPECT_NEAR(ch.sigma_spec * ch.sigma_spec,
                ComponentSpectrum::make(name[0] == 'u' ? Component::u : name[0] == 'v' ? Component::v
                                        : name[0] == 'w' ? Component::w : name[0] == 'p' ? Component::p
                                        : name[0] == 'q' ? Component::q : Component::r, c.parameters).variance(),
                1e-9 * ch.sigma_spec * ch.sigma_spec) << name;
    // The sampled spectrum integrates to the generator's variance (its own process).
    double sum = 0;
    const int n = 1 << 15;
    const double nyq = 3.141592653589793 / 4.0;
    for (int i = 0; i < n; ++i) sum += ch.psd((i + 0.5) * nyq / n) * nyq / n;
    EXPECT_NEAR(sum / (ch.sigma_expected * ch.sigma_expected), 1.0, 2e-3) << name;
  }
  // The rational filters carry less than von Karman's variance (the MATLAB block's fit).
  for (const char* name : {"u", "v", "w"}) {
    const double ratio = m.at(name).sigma_expected / m.at(name).sigma_spec;
    EXPECT_GT(ratio, 0.97) << name;
    EXPECT_LT(ratio, 0.995) << name;
  }
  for (const char* name : {"q", "r"}) EXPECT_LT(m.at(name).sigma_expected / m.at(name).sigma_spec, 0.95) << name;
}

// Beal's recursions at a coarse step: their own lag-1 correlation, not the spec's.
TEST(MethodTargets, DrydenBealIsComparedWithItsOwnRecursion) {
  const RunConfig beal = config("dryden", "dryden-beal", "filter", 100.0, 30.0);
  const RunConfig exact = config("dryden", "dryden-exact", "filter", 100.0, 30.0);
  const auto b = models(beal), e = models(exact);
  for (const char* name : {"u", "v", "w"}) EXPECT_NEAR(b.at(name).sigma_expected / b.at(name).sigma_spec, 1.0, 1e-9) << name;
  // p, q, r at Dx = 100 ft, b = 30 ft: Beal's recursions correlate neighbouring samples where
  // the spec's sampled process hardly does; the target is the recursion's own rho1.
  for (const char* name : {"p", "q", "r"}) {
    EXPECT_LT(b.at(name).rho1, -0.1) << name;
    EXPECT_GT(e.at(name).rho1, -0.05) << name;
  }
}

}  // namespace
}  // namespace gustmc
