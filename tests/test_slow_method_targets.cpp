// Every forming-filter method x rate method against the process it makes: sigma-hat^2 against
// sigma_gen^2 and the counted up-crossings of 0 and 3 sigma against the sampled-Gaussian
// prediction (Owen's T with the method's own rho1), each inside 3.89 standard errors (two-sided
// 1e-4) from the between-record spread; the same data against a model with sigma 5 % off or L 20 %
// off fails.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "gust_statistics.hpp"
#include "gustmc/ensemble_analysis.hpp"
#include "gustmc/ensemble_buffer.hpp"
#include "gustmc/generator_factory.hpp"
#include "gustmc/run_config.hpp"

namespace gustmc {
namespace {

constexpr double kZ = 3.89;

RunSettings settings(const std::string& model, const std::string& method, const std::string& rates,
                     double dx_ft, double wingspan_ft) {
  RunSettings s;
  s.set("turbulence.model", model);
  s.set("generator.method", method);
  s.set("generator.rate_method", rates);
  s.set("generator.vertical_tail_arm_ft", 40.0);
  s.set("generator.horizontal_tail_arm_ft", 30.0);
  s.set("turbulence.wingspan_ft", wingspan_ft);
  s.set("run.dx_ft", dx_ft);
  s.set("run.length_ft", 25000.0 * dx_ft);
  s.set("run.realizations", std::int64_t{256});
  s.set("run.seed", std::int64_t{20261224});
  s.set("analysis.psd_realizations", std::int64_t{8});
  s.set("analysis.acov_realizations", std::int64_t{8});
  s.set("analysis.levels_sigma", std::vector<double>{0.0, 3.0});
  return s;
}

AnalysisResults analyse(const RunConfig& cfg, const EnsembleDescription& compared_with) {
  const auto gen = make_generator(cfg);
  EnsembleAnalysis an(compared_with, cfg.analysis, std::nullopt);
  const std::int64_t block = 64;
  EnsembleBuffer buf(*gen, block);
  for (std::int64_t r0 = 0; r0 < cfg.realizations; r0 += block) {
    generate_parallel(*gen, cfg.seed, std::uint64_t(r0), block, buf.view());
    an.write_block(r0, block, buf.view());
  }
  return an.results();
}

/// The largest |z| of the channel's sigma-hat^2 and its counts at 0 and 3 sigma_gen.
struct Scores {
  double sigma = 0, n0 = 0, n3 = 0;
};
Scores scores(const ChannelResult& c, double dx) {
  Scores s;
  const double g2 = c.model.sigma_expected * c.model.sigma_expected;
  s.sigma = (c.sigma_hat * c.sigma_hat - g2) / stats::mean_square_se(c);
  auto count_z = [&](std::size_t k) {
    const double expected = c.rate_discrete_per_ft[k] * double(c.intervals) * dx;
    return (double(c.up[k]) - expected) / c.up_count_se[k];
  };
  s.n0 = count_z(0);
  s.n3 = count_z(1);
  return s;
}

struct Case {
  const char *model, *method, *rates;
  double dx_ft, wingspan_ft;
};

TEST(MethodTargets, EveryFilterMethodAndRateMethodMatchesItsOwnProcess) {
  const Case cases[] = {
      {"dryden", "dryden-exact", "filter", 4, 100},      {"dryden", "dryden-exact", "differences", 4, 100},
      {"dryden", "dryden-beal", "filter", 4, 100},       {"dryden", "dryden-beal", "differences", 4, 100},
      {"von-karman", "vk-rational", "filter", 4, 100},   {"von-karman", "vk-rational", "differences", 4, 100},
      {"dryden", "dryden-beal", "filter", 100, 30},  // Beal's recursions where they depart from the spec
  };
  for (const Case& k : cases) {
    const RunConfig cfg = resolve_run_config(settings(k.model, k.method, k.rates, k.dx_ft, k.wingspan_ft));
    const AnalysisResults r = analyse(cfg, describe_ensemble(cfg));
    for (const ChannelResult& c : r.channels) {
      const Scores z = scores(c, k.dx_ft);
      const std::string what = std::string(k.method) + " " + k.rates + " Dx " + std::to_string(k.dx_ft) + " " + c.model.name;
      EXPECT_LT(std::fabs(z.sigma), kZ) << what << ": sigma_hat " << c.sigma_hat << " sigma_gen " << c.model.sigma_expected;
      EXPECT_LT(std::fabs(z.n0), kZ) << what << ": N0 count " << c.up[0];
      EXPECT_LT(std::fabs(z.n3), kZ) << what << ": N3 count " << c.up[1];
    }
  }
}

// The same Dryden data (w at 500 ft, L_w = 500 ft) against models with sigma 5 % off and with L 20 %
// off (L_w = h below 1000 ft, MIL-F-8785C §3.7.2.2): each fails.
TEST(MethodTargets, WrongSigmaOrScaleFails) {
  RunSettings right = settings("dryden", "dryden-exact", "filter", 4, 100);
  right.set("run.components", std::vector<std::string>{"w"});
  right.set("turbulence.altitude_ft", 500.0);
  right.set("turbulence.w20_kt", 30.0);
  const RunConfig cfg = resolve_run_config(right);
  const Scores ok = scores(analyse(cfg, describe_ensemble(cfg)).channels.at(0), 4);
  EXPECT_LT(std::fabs(ok.sigma), kZ);
  EXPECT_LT(std::fabs(ok.n0), kZ);

  RunSettings sigma_off = right;
  sigma_off.set("turbulence.w20_kt", 31.5);  // sigma_w = 0.1 W20: 5 % more
  const Scores s = scores(analyse(cfg, describe_ensemble(resolve_run_config(sigma_off))).channels.at(0), 4);
  EXPECT_GT(std::fabs(s.sigma), kZ) << "sigma 5 % off passed";

  RunSettings scale_off = right;
  scale_off.set("turbulence.altitude_ft", 600.0);  // L_w = 600 ft: 20 % more, sigma_w unchanged
  const Scores l = scores(analyse(cfg, describe_ensemble(resolve_run_config(scale_off))).channels.at(0), 4);
  EXPECT_GT(std::fabs(l.n0), kZ) << "L 20 % off passed";
}

}  // namespace
}  // namespace gustmc
