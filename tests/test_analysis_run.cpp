// The analysis inside `gustmc run` (in-situ) and `gustmc analyze` (from the stored file): the same
// numbers bit for bit whatever the block sizes, output.store = statistics keeps only the first rows
// but gives the same analysis, the loads histories are the response of the stored gusts, and every
// bad input gets one clear message.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "analysis_config.hpp"
#include "ensemble_h5.hpp"
#include "gustmc/analysis_file.hpp"
#include "gustmc/analyze_job.hpp"
#include "gustmc/run_job.hpp"
#include "gustmc/cuda_generator.hpp"
#include "gustmc/block_scheduler.hpp"
#include "gustmc/generator_factory.hpp"
#include "gustmc/pattern_ensemble.hpp"
#include "gustmc/error.hpp"
#include "gustmc/ensemble_analysis.hpp"
#include "gustmc/state_space.hpp"
#include "gustmc/dryden_ensemble.hpp"
#include "gustmc/loads_model.hpp"
#include "gustmc/run_config.hpp"

using namespace gustmc;
using test::H5File;
using test::TempDir;

namespace {

RunConfig small(const std::string& path, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> e = {"run.block_realizations=16"};
  e.insert(e.end(), extra.begin(), extra.end());
  return test::small_analysis_config(path, 40, e);
}

RunSummary run(const RunConfig& c) {
  const auto gen = make_generator(c);
  return run_with_analysis(c, *gen);
}

void expect_same(const AnalysisResults& a, const AnalysisResults& b) {
  ASSERT_EQ(a.channels.size(), b.channels.size());
  EXPECT_EQ(a.realizations, b.realizations);
  for (std::size_t i = 0; i < a.channels.size(); ++i) {
    const ChannelResult &x = a.channels[i], &y = b.channels[i];
    SCOPED_TRACE(x.model.name);
    EXPECT_EQ(x.model.name, y.model.name);
    EXPECT_EQ(x.sigma_hat, y.sigma_hat);
    EXPECT_EQ(x.kurtosis, y.kurtosis);
    EXPECT_EQ(x.realization_sigma, y.realization_sigma);
    EXPECT_EQ(x.psd_hat, y.psd_hat);
    EXPECT_EQ(x.acov_hat, y.acov_hat);
    EXPECT_EQ(x.up, y.up);
    EXPECT_EQ(x.down, y.down);
    EXPECT_EQ(x.up_count_se, y.up_count_se);
    EXPECT_EQ(x.record_max, y.record_max);
  }
  ASSERT_EQ(a.loads.size(), b.loads.size());
  for (std::size_t i = 0; i < a.loads.size(); ++i) {
    EXPECT_EQ(a.loads[i].mc_sigma, b.loads[i].mc_sigma);
    EXPECT_EQ(a.loads[i].mc_n0_per_s, b.loads[i].mc_n0_per_s);
    EXPECT_EQ(a.loads[i].mc_design_level, b.loads[i].mc_design_level);
    EXPECT_EQ(a.loads[i].psd_sigma, b.loads[i].psd_sigma);
  }
}

}  // namespace

TEST(AnalysisRun, InSituEqualsAnalyzeOfTheStoredFile) {
  TempDir dir;
  const RunConfig c = small(dir / "a.h5");
  const RunSummary r = run(c);
  ASSERT_TRUE(r.analysis);
  ASSERT_EQ(r.analysis->channels.size(), 4u);  // u, w, delta_nz, q
  EXPECT_EQ(r.analysis->channels[2].model.name, "delta_nz");
  {
    H5File f(dir / "a.h5");
    EXPECT_EQ(f.attr_string("/analysis", "format"), "gustmc-analysis");
    EXPECT_EQ(f.attr_int("/analysis", "format_version"), 1);
    EXPECT_EQ(f.attr_string("/analysis", "source"), "in-situ (gustmc run)");
    EXPECT_EQ(f.attr_double("/analysis/w", "sigma_hat"), r.analysis->channels[1].sigma_hat);
    EXPECT_EQ(f.read_doubles("/analysis/loads/delta_nz/psd_hat"), r.analysis->channels[2].psd_hat);
    EXPECT_TRUE(f.has_attribute("/analysis/loads/delta_nz", "psd_a_bar"));
    // Exceedance per hour of flight (per ft x V x 3600 s/h) and levels in each channel's unit
    // (level = level_sigma x sigma_generated), for a gust component and a load.
    const double V = f.attr_double("/analysis", "airspeed_fps");
    for (const char* ch : {"/analysis/w", "/analysis/loads/delta_nz"}) {
      SCOPED_TRACE(ch);
      const std::string g = ch;
      const double sigma = f.attr_double(g, "sigma_generated");
      EXPECT_EQ(f.attr_string(g + "/level", "units"), f.attr_string(g, "unit"));
      const auto level = f.read_doubles(g + "/level"), level_sigma = f.read_doubles(g + "/level_sigma");
      ASSERT_EQ(level_sigma.size(), level.size());
      for (std::size_t i = 0; i < level.size(); ++i)
        EXPECT_NEAR(level_sigma[i] * sigma, level[i], 1e-12 * (1 + level[i]));
      EXPECT_DOUBLE_EQ(level_sigma[2], 1.0);  // analysis.levels_sigma: 0, 0.5, 1, ...
      for (const char* r : {"rate_up", "rate_down", "rate_ci_lo", "rate_ci_hi", "rate_rice",
                            "rate_discrete"}) {
        SCOPED_TRACE(r);
        const auto per_ft = f.read_doubles(g + "/" + r + "_per_ft");
        const auto per_h = f.read_doubles(g + "/" + r + "_per_hour");
        ASSERT_EQ(per_h.size(), per_ft.size());
        for (std::size_t i = 0; i < per_ft.size(); ++i)
          EXPECT_NEAR(per_h[i], per_ft[i] * V * 3600.0, 1e-12 * per_h[i]);
      }
      EXPECT_GT(f.read_doubles(g + "/rate_up_per_hour")[0], 1000.0);  // N0 of order 1/s
    }
  }
  {  // the table: up-crossings per hour at 1-4 sigma, the levels in each channel's unit
    const std::string t = format_analysis_table(*r.analysis);
    EXPECT_NE(t.find("up-crossings of +y per hour of flight"), std::string::npos) << t;
    const ChannelResult& w = r.analysis->channels[1];
    std::size_t k1 = 0;
    while (k1 < w.levels.size() && std::fabs(w.levels[k1] / w.model.sigma_expected - 1.0) > 1e-9) ++k1;
    ASSERT_LT(k1, w.levels.size());
    char cell[64];
    const double n_h = w.rate_up_per_ft[k1] * r.analysis->airspeed_fps * 3600.0;
    std::snprintf(cell, sizeof cell, n_h >= 1e4 ? " %9.4g %9.0f" : " %9.4g %9.4g", w.levels[k1], n_h);
    const std::size_t row = t.find("\n  w ", t.find("up-crossings of +y per hour of flight"));
    ASSERT_NE(row, std::string::npos) << t;
    const std::string line = t.substr(row + 1, t.find('\n', row + 1) - row - 1);
    EXPECT_NE(line.find(std::string(" ft/s ") + " " + cell), std::string::npos) << line << "\n" << cell;
  }
  // Analysed again from the file, read in blocks of 24 (the run made blocks of 16).
  const FileAnalysis fa = analyze_ensemble_file(dir / "a.h5", {}, 24);
  expect_same(*r.analysis, fa.results);
  H5File g(dir / "a.h5");
  EXPECT_EQ(g.attr_string("/analysis", "source"), "gustmc analyze");
}

// A Dryden run generates its granules channel by channel (w with q in one pass, u alone), each
// analysed while in cache (prepare_components), the loads response once both are there: the same
// bits as the analysis of the stored file, which takes whole blocks.
TEST(AnalysisRun, DrydenChannelByChannelEqualsAnalyzeOfTheStoredFile) {
  TempDir dir;
  const RunConfig c = small(dir / "d.h5", {"generator.method=dryden-exact", "turbulence.model=dryden",
                                           "run.components=u,w,q", "generator.rate_method=filter"});
  const auto gen = make_generator(c);
  ASSERT_EQ(gen->component_groups().size(), 2u);
  const RunSummary r = run_with_analysis(c, *gen);
  ASSERT_TRUE(r.analysis);
  ASSERT_EQ(r.analysis->channels.size(), 5u);  // u, w, q, delta_nz, q (the pitch rate)
  const FileAnalysis fa = analyze_ensemble_file(dir / "d.h5", {}, 24);
  expect_same(*r.analysis, fa.results);
}

// Long records past the PSD and autocovariance subsets go in pieces of 8192 samples (generate_pieces
// -> prepare_piece, each piece read while in cache): the same statistics, bit for bit, as a run
// that stores every history and analyses whole granules, with and without the 747 (its response
// run piece by piece from the carried state, its 2 s transient skipped inside the first piece);
// stored rows or stored /loads histories keep the whole-record path.
TEST(AnalysisRun, LongRecordsInPiecesGiveTheSameStatistics) {
  TempDir dir;
  const std::vector<std::string> common = {"run.length_ft=70000", "loads.model=none",
                                           "analysis.psd_realizations=16",
                                           "analysis.acov_realizations=16",
                                           "generator.method=sos-rotation"};
  auto with = [&](std::vector<std::string> e) {
    e.insert(e.begin(), common.begin(), common.end());
    return e;
  };
  const RunConfig full = test::small_analysis_config(dir / "full.h5", 48, with({}));
  ASSERT_EQ(full.grid.samples, 17500);
  const RunSummary a = run(full);
  EXPECT_EQ(a.write.stats.pieced_realizations, 0);  // every history stored
  const RunSummary b = run(test::small_analysis_config(
      dir / "stats.h5", 48, with({"output.store=statistics", "output.keep_histories=0"})));
  EXPECT_EQ(b.write.stats.pieced_realizations, 32);  // realizations 16 ... 47
  expect_same(*a.analysis, *b.analysis);
  for (std::size_t c = 0; c < 2; ++c) {
    EXPECT_EQ(a.write.stats.moments[c].sum, b.write.stats.moments[c].sum);
    EXPECT_EQ(a.write.stats.moments[c].sum_squares, b.write.stats.moments[c].sum_squares);
  }
  const std::vector<std::string> loads = {"run.length_ft=70000", "analysis.psd_realizations=16",
                                          "analysis.acov_realizations=16", "generator.method=sos-rotation"};
  auto with_loads = [&](std::vector<std::string> e) {
    e.insert(e.begin(), loads.begin(), loads.end());
    return e;
  };
  const RunSummary d = run(test::small_analysis_config(dir / "loads_full.h5", 48, with_loads({})));
  ASSERT_EQ(d.analysis->loads.size(), 2u);  // the 747: delta_nz, pitch_rate
  EXPECT_EQ(d.write.stats.pieced_realizations, 0);
  const RunSummary c = run(test::small_analysis_config(
      dir / "loads.h5", 48, with_loads({"output.store=statistics", "output.keep_histories=0"})));
  EXPECT_EQ(c.write.stats.pieced_realizations, 32);
  expect_same(*d.analysis, *c.analysis);
  const RunSummary e = run(test::small_analysis_config(
      dir / "loads_kept.h5", 48, with_loads({"output.store=statistics", "output.keep_histories=4"})));
  EXPECT_EQ(e.write.stats.pieced_realizations, 0);  // /loads histories of the first 4 are stored
  expect_same(*d.analysis, *e.analysis);
  // A transient longer than a piece (70 s = 8750 samples): the first piece adds nothing to the
  // loads records, the second starts them part way.
  const RunSummary f = run(test::small_analysis_config(dir / "skip_full.h5", 48, with_loads({"loads.skip_s=70"})));
  const RunSummary g = run(test::small_analysis_config(
      dir / "skip.h5", 48,
      with_loads({"loads.skip_s=70", "output.store=statistics", "output.keep_histories=0"})));
  EXPECT_EQ(g.write.stats.pieced_realizations, 32);
  expect_same(*f.analysis, *g.analysis);
}

// q and r have no closed-form autocorrelation; the analysis' target is the cosine transform of
// the sampled spectrum (ChannelModel::autocorrelation). dryden-exact with the MIL-F-8785C rate
// filters samples the continuous process exactly, so its discrete system's C Phi^l P C' is the
// sampled process' R at every lag: the target must equal it (to the quadrature's 1e-5 of
// sigma^2), and a target for L 20 % off must not.
TEST(AnalysisRun, RateAutocorrelationTargetIsTheSampledProcess) {
  auto models_for = [](double scale_w) {
    RunConfig c = small("unused.h5", {"generator.method=dryden-exact", "turbulence.model=dryden",
                                       "run.components=v,w,q,r", "generator.rate_method=filter",
                                       "loads.model=none"});
    c.parameters.L_w_ft *= scale_w;
    c.parameters.L_v_ft *= scale_w;
    auto gen = make_generator(c);
    auto models = channel_models(gen->description(), std::nullopt);
    return std::make_pair(std::move(models), std::move(gen));
  };
  const auto [models, gen] = models_for(1.0);
  const auto [wrong, wrong_gen] = models_for(1.2);
  const auto& dryden = dynamic_cast<const DrydenEnsemble&>(*gen);
  const double dx = gen->dx_ft();
  int checked = 0;
  for (const DrydenChannelPlan& ch : dryden.channels()) {
    if (!ch.has_rate) continue;
    const std::size_t i = ch.rate == Component::q ? 2 : 3;
    ASSERT_EQ(models[i].name, component_name(ch.rate));
    ASSERT_TRUE(models[i].autocorrelation);
    const double r0 = output_autocovariance(ch.system, 1, 0);
    double worst_wrong = 0;
    for (long l : {0L, 1L, 2L, 5L, 20L, 100L, 256L, 1000L}) {
      const double exact = output_autocovariance(ch.system, 1, l);
      EXPECT_NEAR(models[i].autocorrelation(double(l) * dx), exact, 1e-5 * r0)
          << component_name(ch.rate) << " lag " << l;
      worst_wrong = std::max(worst_wrong, std::abs(wrong[i].autocorrelation(double(l) * dx) - exact));
    }
    EXPECT_GT(worst_wrong, 1e-2 * r0) << component_name(ch.rate);
    ++checked;
  }
  EXPECT_EQ(checked, 2);
}

// The statistics of a block prepared granule by granule from contiguous copies (as run_ensemble's
// per-thread buffers deliver them), in any order, equal those computed by write_block alone; the
// loads histories handed on are the same values.
TEST(AnalysisRun, PreparedGranulesEqualTheWholeBlock) {
  TempDir dir;
  const RunConfig c = small(dir / "a.h5");
  const auto gen = make_generator(c);
  const std::int64_t rows = 48;  // the block buffer (40 realizations used)
  EnsembleBuffer block(*gen, rows);
  generate_parallel(*gen, c.seed, 0, c.realizations, block.view());
  std::vector<float> loads_whole, loads_granules;
  auto sink_into = [&](std::vector<float>& dst) {
    return [&dst, &c](std::int64_t, std::int64_t count, const std::vector<float*>& o, std::int64_t ld) {
      for (const float* p : o)
        for (std::int64_t k = 0; k < c.grid.samples; ++k) dst.insert(dst.end(), p + k * ld, p + k * ld + count);
    };
  };
  EnsembleAnalysis whole(gen->description(), c.analysis, make_loads_model(c));
  whole.set_loads_history_sink(sink_into(loads_whole));
  whole.write_block(0, c.realizations, block.view());
  EnsembleAnalysis parts(gen->description(), c.analysis, make_loads_model(c));
  parts.set_loads_history_sink(sink_into(loads_granules));
  EnsembleBuffer granule(*gen, 16);
  for (std::int64_t r0 : {32, 0, 16}) {  // out of order, the last one partial (8 of 16)
    const std::int64_t r1 = std::min<std::int64_t>(c.realizations, r0 + 16);
    const BatchView<float> b = block.view(), g = granule.view();
    for (Component comp : gen->components())
      for (std::int64_t k = 0; k < c.grid.samples; ++k)
        std::copy(b[comp] + k * b.ld + r0, b[comp] + k * b.ld + r0 + 16, g[comp] + k * g.ld);
    parts.granule_consumer()->prepare_granule({0, rows, r0, r1}, g);
  }
  parts.write_block(0, c.realizations, block.view());
  expect_same(whole.results(), parts.results());
  EXPECT_EQ(loads_whole, loads_granules);
  EXPECT_THROW(parts.granule_consumer()->prepare_granule({48, rows, 40, 56}, granule.view()), Error);
}

// analysis.psd_realizations / acov_realizations: the PSD and autocovariance of a 40-realization
// run limited to the first 16 are exactly those of the 16-realization run; every other statistic
// still covers all 40 (a limit of 0 means all).
TEST(AnalysisRun, PsdAndAutocovarianceFromTheFirstRealizations) {
  TempDir dir;
  const RunSummary limited = run(small(dir / "a.h5", {"analysis.psd_realizations=16",
                                                      "analysis.acov_realizations=16"}));
  const RunSummary first = run(small(dir / "b.h5", {"run.realizations=16",
                                                    "analysis.psd_realizations=0",
                                                    "analysis.acov_realizations=0"}));
  const RunSummary all = run(small(dir / "c.h5", {"analysis.psd_realizations=0"}));
  ASSERT_TRUE(limited.analysis && first.analysis && all.analysis);
  for (std::size_t i = 0; i < limited.analysis->channels.size(); ++i) {
    const ChannelResult &l = limited.analysis->channels[i], &f = first.analysis->channels[i],
                        &a = all.analysis->channels[i];
    SCOPED_TRACE(l.model.name);
    EXPECT_EQ(l.psd_hat, f.psd_hat);
    EXPECT_EQ(l.psd_dof, f.psd_dof);
    EXPECT_EQ(l.acov_hat, f.acov_hat);
    EXPECT_NE(l.psd_hat, a.psd_hat);
    EXPECT_EQ(l.realization_sigma.size(), 40u);
    EXPECT_EQ(l.sigma_hat, a.sigma_hat);
    EXPECT_EQ(l.up, a.up);
  }
}

TEST(AnalysisRun, LoadsHistoriesAreTheResponseOfTheStoredGusts) {
  TempDir dir;
  const RunConfig c = small(dir / "a.h5");
  run(c);
  H5File f(dir / "a.h5");
  const std::vector<float> nz = f.read_floats("/loads/delta_nz");
  ASSERT_EQ(nz.size(), std::size_t(c.realizations * c.grid.samples));
  const auto gen = make_generator(c);
  EnsembleBuffer block(*gen, c.realizations);
  generate_parallel(*gen, c.seed, 0, c.realizations, block.view());
  const LoadsModel m = *make_loads_model(c);
  std::vector<float> out(std::size_t(2 * block.view().ld * c.grid.samples));
  float* outs[] = {out.data(), out.data() + block.view().ld * c.grid.samples};
  run_loads_response(m, block.view(), c.realizations, outs);
  for (std::int64_t r : {0, 17, 39})
    for (std::int64_t n : {0, 1, 999, 1999})
      EXPECT_EQ(nz[std::size_t(r * c.grid.samples + n)], outs[0][n * block.view().ld + r]) << r << " " << n;
}

TEST(AnalysisRun, StatisticsStoreKeepsTheFirstRowsAndTheSameAnalysis) {
  TempDir dir;
  const RunSummary full = run(small(dir / "full.h5"));
  const RunSummary stats = run(small(dir / "stats.h5", {"output.store=statistics",
                                                        "output.keep_histories=4"}));
  expect_same(*full.analysis, *stats.analysis);
  // The run's own moments (the summary, the sigma_hat attributes): from the engine's pass over the
  // stored rows, from the analysis' records for the others (provides_realization_sums), and from
  // the engine alone without an analysis: the same bits.
  const RunSummary plain = run(small(dir / "plain.h5", {"analysis.enabled=false"}));
  ASSERT_EQ(stats.write.stats.moments.size(), 2u);
  for (std::size_t c = 0; c < 2; ++c) {
    EXPECT_EQ(stats.write.stats.moments[c].sum, full.write.stats.moments[c].sum);
    EXPECT_EQ(stats.write.stats.moments[c].sum_squares, full.write.stats.moments[c].sum_squares);
    EXPECT_EQ(stats.write.stats.moments[c].sum_squares, plain.write.stats.moments[c].sum_squares);
    EXPECT_EQ(stats.write.stats.moments[c].count, plain.write.stats.moments[c].count);
  }
  H5File f(dir / "stats.h5"), g(dir / "full.h5");
  EXPECT_EQ(f.shape("/w"), (std::vector<hsize_t>{4, 2000}));
  EXPECT_EQ(f.shape("/loads/delta_nz"), (std::vector<hsize_t>{4, 2000}));
  const auto a = f.read_floats("/w"), b = g.read_floats("/w");
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(float)));
  EXPECT_EQ(f.attr_double("/analysis/w", "sigma_hat"), g.attr_double("/analysis/w", "sigma_hat"));
  try {
    analyze_ensemble_file(dir / "stats.h5", {});
    ADD_FAILURE() << "analyze of a statistics-only file must fail";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("statistics only"), std::string::npos) << e.what();
  }
}

TEST(AnalysisRun, BadInputsNameTheirKey) {
  auto message = [](std::vector<std::string> sets) -> std::string {
    try {
      const RunConfig c = small("unused.h5", std::move(sets));
      (void)make_loads_model(c);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message({"loads.inputs=[\"v\"]"}).find("loads.inputs"), std::string::npos);
  EXPECT_NE(message({"analysis.levels_sigma=[1, -2]"}).find("analysis.levels_sigma"), std::string::npos);
  EXPECT_NE(message({"analysis.welch_segment=255"}).find("analysis.welch_segment"), std::string::npos);
  EXPECT_NE(message({"output.store=everything"}).find("output.store"), std::string::npos);
  EXPECT_NE(message({"output.keep_histories=41"}).find("output.keep_histories"), std::string::npos);
  EXPECT_NE(message({"loads.model=state-space", "loads.states=2", "loads.A=[1, 2, 3]",
                     "loads.B=[1, 1]", "loads.C=[1, 0]", "loads.outputs=[\"y\"]"})
                .find("loads.A"),
            std::string::npos);
  // An unstable mode has no stationary response.
  EXPECT_NE(message({"loads.model=transfer-function", "loads.numerator=[1]",
                     "loads.denominator=[1, -0.5]", "loads.outputs=[\"y\"]"})
                .find("stable"),
            std::string::npos);
}

TEST(AnalysisRun, AnalyzeCommandReportsAndRejects) {
  TempDir dir;
  run(small(dir / "a.h5"));
  const std::string bin = test::gustmc_binary();
  auto r = test::run_command(bin + " analyze " + dir / "a.h5" + " -o " + dir / "b.h5", dir / "out.txt");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("PSD method (CS-25.341(b)) vs Monte Carlo"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("delta_nz"), std::string::npos);
  r = test::run_command(bin + " analyze " + dir / "missing.h5" + " -o " + dir / "m.h5", dir / "out.txt");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("missing.h5"), std::string::npos) << r.output;
  // --backend cuda where none can run: one message naming the key, nothing written
  r = test::run_command(bin + " run --backend cuda --set run.realizations=2 -o " + dir / "g.h5",
                        dir / "out.txt");
  if (!cuda_backend_available()) {
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("generator.backend"), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "g.h5"));
  } else {
    EXPECT_EQ(r.exit_code, 0) << r.output;
  }
  // --backend auto: the GPU where one is present, else the CPU plan (recorded in the file)
  r = test::run_command(bin + " run --backend auto --quiet --set run.realizations=2 "
                              "--set run.length_ft=4000 -o " + dir / "auto.h5",
                        dir / "out.txt");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  if (r.exit_code == 0) {
    EXPECT_EQ(H5File(dir / "auto.h5").attr_string("/", "backend").rfind(
                  cuda_backend_available() ? "cuda" : "cpu-", 0),
              0u);
  }
  r = test::run_command(bin + " analyze " + dir / "a.h5" + " --in-place --set run.seed=3", dir / "out.txt");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("analysis.* and loads.* keys only"), std::string::npos) << r.output;
}
