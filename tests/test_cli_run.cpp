// `gustmc run` end to end: the CLI on small configurations, files read back with the HDF5 C API,
// reproducibility across OMP_NUM_THREADS and block size, sub-ranges, sigma-hat against a derived
// band, and every bad-input case (message, exit code, nothing left under the output directory).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "ensemble_h5.hpp"
#include "gust_statistics.hpp"
#include "gustmc/generator_factory.hpp"
#include "gustmc/pattern_ensemble.hpp"
#include "gustmc/equal_power_segmentation.hpp"
#include "gustmc/run_config.hpp"
#include "gustmc/spectrum.hpp"

namespace gustmc {
namespace {

using test::CommandResult;
using test::H5File;
using test::TempDir;

struct Cli {
  TempDir out, logs;
  CommandResult run(const std::string& args, const std::string& env = "") {
    return test::run_command(env + " " + test::gustmc_binary() + " run " + args, logs / "log.txt");
  }
  std::string path(const std::string& name) const { return out / name; }
};

const char* kPattern =
    "--set generator.method=test-pattern --set loads.model=none --set run.components=u,v --set run.realizations=40 "
    "--set run.length_ft=400 --set run.seed=5";

TEST(CliRun, PrintDefaultIsAConfigurationFile) {
  Cli cli;
  const CommandResult r = cli.run("--print-default");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("[turbulence]"), std::string::npos);
  EXPECT_NE(r.output.find("realizations = 1000"), std::string::npos);
  EXPECT_NE(r.output.find("method = \"sos-reinsch\""), std::string::npos);
  // It is accepted back as a file.
  { std::ofstream(cli.logs / "default.toml") << r.output; }
  const CommandResult again =
      cli.run(cli.logs / "default.toml" + " --quiet --set run.realizations=2 --set "
                                          "run.length_ft=400 --set loads.model=none -o " + cli.path("d.h5"));
  EXPECT_EQ(again.exit_code, 0) << again.output;
}

TEST(CliRun, PatternRunWritesTheKnownValuesAndASummary) {
  Cli cli;
  const CommandResult r = cli.run(std::string(kPattern) + " -o " + cli.path("p.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("sigma_hat"), std::string::npos);
  EXPECT_NE(r.output.find("realizations/s"), std::string::npos);
  EXPECT_EQ(cli.out.entries(), std::vector<std::string>{"p.h5"});
  H5File f(cli.path("p.h5"));
  EXPECT_EQ(f.shape("u"), (std::vector<hsize_t>{40, 100}));
  const std::vector<float> v = f.read_floats("v");
  for (std::int64_t i = 0; i < 40; ++i)
    for (std::int64_t n = 0; n < 100; ++n)
      ASSERT_EQ(v[i * 100 + n], pattern_value(5, Component::v, i, n));
}

std::vector<float> dataset(const std::string& path, const char* name) {
  return H5File(path).read_floats(name);
}

TEST(CliRun, BitIdenticalAcrossThreadsAndBlockSizes) {
  Cli cli;
  struct Method {
    const char* args;
    const char* comps[3];
  };
  const Method methods[] = {
      {"--set generator.method=sos-rotation --set run.components=u,w", {"u", "w", nullptr}},
      {"--set generator.method=dryden-exact --set turbulence.model=dryden "
       "--set run.components=u,v,w",
       {"u", "v", "w"}},
  };
  for (const Method& m : methods) {
    const std::string common = std::string(m.args) +
                               " --quiet --force --set loads.model=none --set run.realizations=96 --set run.length_ft=2000 ";
    ASSERT_EQ(cli.run(common + "--set run.block_realizations=16 -o " + cli.path("a.h5"),
                      "OMP_NUM_THREADS=1")
                  .exit_code,
              0);
    ASSERT_EQ(cli.run(common + "--set run.block_realizations=48 -o " + cli.path("b.h5"),
                      "OMP_NUM_THREADS=2")
                  .exit_code,
              0);
    ASSERT_EQ(cli.run(common + "-o " + cli.path("c.h5"), "OMP_NUM_THREADS=3").exit_code, 0);
    for (const char* c : m.comps) {
      if (!c) continue;
      const auto a = dataset(cli.path("a.h5"), c), b = dataset(cli.path("b.h5"), c),
                 d = dataset(cli.path("c.h5"), c);
      ASSERT_EQ(a.size(), 96u * 500);
      EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * 4), 0) << m.args << " " << c;
      EXPECT_EQ(std::memcmp(a.data(), d.data(), a.size() * 4), 0) << m.args << " " << c;
    }
  }
}

TEST(CliRun, SubRangeIsBitIdenticalToThoseRowsOfTheFullRun) {
  Cli cli;
  const std::string common =
      "--quiet --set run.components=u,q --set loads.model=none --set run.length_ft=2000 --set run.realizations=64 ";
  ASSERT_EQ(cli.run(common + "-o " + cli.path("full.h5")).exit_code, 0);
  const CommandResult r = cli.run(common + "--realizations 10:40 -o " + cli.path("part.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  H5File part(cli.path("part.h5"));
  EXPECT_EQ(part.attr_int("/", "first_realization"), 10);
  EXPECT_EQ(part.shape("u"), (std::vector<hsize_t>{30, 500}));
  for (const char* c : {"u", "q"}) {
    const auto full = dataset(cli.path("full.h5"), c), sub = part.read_floats(c);
    EXPECT_EQ(std::memcmp(sub.data(), full.data() + 10 * 500, sub.size() * 4), 0) << c;
  }
}

// sigma-hat of the SoS u and w against K A^2 / 2, the variance the segmentation specifies.
// With fixed frequencies theta_k = Omega_k Dx and iid uniform phases, the per-realization mean
// square S = (1/N) sum_n x_n^2 has exactly
//   Var S = A^4 [ sum_k |D(2 theta_k)|^2 / 8 + sum_{k<j} (|D(theta_k - theta_j)|^2 +
//                                                       |D(theta_k + theta_j)|^2) / 2 ],
// D(w) = (1/N) sum_n e^{i w n}, since every product of sines is a cosine of an independent
// uniform phase combination; realizations are independent, so the mean over R has Var S / R and
// is near normal (R = 1024 sums). Two-sided alpha = 1e-4 per component, Sidak over 2 components.
TEST(CliRun, SigmaHatWithinTheSamplingBandAndFivePercentOffIsRejected) {
  Cli cli;
  const std::int64_t R = 1024, N = 5000;
  const std::string file = cli.path("s.h5");
  const CommandResult r = cli.run("--quiet --set generator.method=sos-rotation "
                                  "--set run.components=u,w --set run.realizations=1024 "
                                  "--set run.length_ft=20000 --set run.seed=2024 -o " + file);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  RunSettings s;
  s.set_assignment("run.length_ft=20000");
  const RunConfig cfg = resolve_run_config(s);
  const double z =
      stats::normal_quantile(1 - 0.5 * stats::sidak_alpha(1e-4, 2));
  H5File f(file);
  for (Component c : {Component::u, Component::w}) {
    SegmentationOptions o;
    o.fraction = cfg.generator.fraction;
    o.tail = cfg.generator.tail;
    o.omega_max_rad_per_ft = cfg.generator.omega_max_rad_per_ft;
    const Segmentation seg = equal_power_segmentation(ComponentSpectrum::make(c, cfg.parameters), o);
    const double A = seg.amplitude, expected = seg.generated_variance();
    auto D2 = [&](double w) {  // |D(w)|^2
      const double s2 = std::sin(0.5 * w);
      if (std::fabs(s2) < 1e-300) return 1.0;
      const double d = std::sin(0.5 * w * N) / (N * s2);
      return d * d;
    };
    std::vector<double> th;
    for (const Segment& g : seg.segments) th.push_back(g.omega_centroid * cfg.grid.dx_ft);
    double var = 0;
    for (std::size_t k = 0; k < th.size(); ++k) {
      var += D2(2 * th[k]) / 8;
      for (std::size_t j = k + 1; j < th.size(); ++j)
        var += 0.5 * (D2(th[k] - th[j]) + D2(th[k] + th[j]));
    }
    const double sd = std::sqrt(A * A * A * A * var / R);
    const std::vector<float> x = f.read_floats(std::string(component_name(c)));
    double sum2 = 0;
    for (float v : x) sum2 += static_cast<double>(v) * v;
    const double S = sum2 / static_cast<double>(R * N);
    EXPECT_NEAR(S, expected, z * sd) << component_name(c) << " sd/E = " << sd / expected;
    // A generator whose sigma is 5 % off (variance x 1.1025) fails the same check.
    EXPECT_GT(std::fabs(S - 1.1025 * expected), z * sd) << component_name(c);
    EXPECT_GT(std::fabs(S - expected / 1.1025), z * sd) << component_name(c);
    // The summary attribute is the same estimate.
    EXPECT_NEAR(f.attr_double(std::string(component_name(c)), "sigma_hat"), std::sqrt(S),
                1e-9 * std::sqrt(S));
  }
}

struct BadCase {
  const char* args;
  const char* message;  // a substring of the one-line error
};

TEST(CliRun, BadInputsGiveOneMessageAndExitCodeTwoAndNoFile) {
  Cli cli;
  { std::ofstream(cli.logs / "bad.toml") << "[run\nrealizations = 3\n"; }
  { std::ofstream(cli.logs / "typo.toml") << "[run]\nrealisations = 3\n"; }
  const std::string bad_toml = cli.logs / "bad.toml", typo_toml = cli.logs / "typo.toml";
  const BadCase cases[] = {
      {"--set run.realisations=5", "run.realisations: unknown key (did you mean 'run.realizations'?)"},
      {"--set generator.method=sos-magic", "generator.method: unknown value 'sos-magic'"},
      {"--set turbulence.model=karman", "turbulence.model"},
      {"--set turbulence.altitude_ft=-5", "turbulence.altitude_ft: -5 is outside"},
      {"--set run.realizations=0", "run.realizations: 0 is outside"},
      {"--set run.realizations=many", "run.realizations: expected an integer"},
      {"--set output.compression=zstd", "output.compression: unknown value 'zstd'"},
      {"--set run.dx_ft=5000", "run.dx_ft: 5000 ft is outside"},
      {"--set generator.method=dryden-exact --set turbulence.model=dryden", "vertical_tail_arm_ft"},
      {"--realizations 9:3", "--realizations"},
      {"nofile.toml", "cannot read the configuration file"},
      {bad_toml.c_str(), "bad.toml"},
      {typo_toml.c_str(), "did you mean 'run.realizations'"},
  };
  for (const BadCase& b : cases) {
    const CommandResult r = cli.run(std::string(b.args) + " -o " + cli.path("x.h5"));
    EXPECT_EQ(r.exit_code, 2) << b.args << "\n" << r.output;
    EXPECT_NE(r.output.find(b.message), std::string::npos) << b.args << "\n" << r.output;
    EXPECT_NE(r.output.find("gustmc: error: "), std::string::npos) << r.output;
    EXPECT_TRUE(cli.out.entries().empty()) << b.args;
  }
  const CommandResult nodir = cli.run(std::string(kPattern) + " -o " + cli.path("no/such/x.h5"));
  EXPECT_EQ(nodir.exit_code, 2);
  EXPECT_NE(nodir.output.find("does not exist"), std::string::npos) << nodir.output;
  EXPECT_TRUE(cli.out.entries().empty());
}

TEST(CliRun, ExistingOutputNeedsForce) {
  Cli cli;
  { std::ofstream(cli.path("keep.h5")) << "precious"; }
  const CommandResult r = cli.run(std::string(kPattern) + " -o " + cli.path("keep.h5"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("exists (use --force"), std::string::npos) << r.output;
  std::string content;
  std::ifstream(cli.path("keep.h5")) >> content;
  EXPECT_EQ(content, "precious");
  EXPECT_EQ(cli.run(std::string(kPattern) + " --force -o " + cli.path("keep.h5")).exit_code, 0);
  EXPECT_EQ(H5File(cli.path("keep.h5")).attr_string("/", "format"), "gustmc-ensemble");
  EXPECT_EQ(cli.out.entries().size(), 1u);
}

// A full disk, simulated by a file-size limit (the write fails with EFBIG, as with ENOSPC).
TEST(CliRun, DiskFullGivesOneMessageAndNoFile) {
  Cli cli;
  const CommandResult r =
      test::run_command("ulimit -f 256 && " + test::gustmc_binary() +
                            " run --set generator.method=test-pattern --set loads.model=none --set run.realizations=400 "
                            "--set run.length_ft=4000 -o " + cli.path("big.h5"),
                        cli.logs / "log.txt");  // 400 x 1000 x 6 x 4 B = 9.6 MB > 128 KiB
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("File too large"), std::string::npos) << r.output;
  EXPECT_TRUE(cli.out.entries().empty());
}

TEST(CliRun, InterruptLeavesNoFile) {
  Cli cli;
  // sos-exact-libm (std::sin per term-sample) runs for minutes at this size: SIGINT after 1 s.
  const std::string cmd = test::gustmc_binary() +
                          " run --quiet --set generator.method=sos-exact-libm --set loads.model=none --set "
                          "run.components=u --set run.realizations=4000 -o " + cli.path("i.h5");
  const CommandResult r = test::run_command(
      "{ (" + cmd + ") & pid=$!; sleep 1; kill -INT $pid; wait $pid; echo rc=$?; }",
      cli.logs / "log.txt");
  EXPECT_NE(r.output.find("rc=130"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("interrupted"), std::string::npos) << r.output;
  EXPECT_TRUE(cli.out.entries().empty());
}

TEST(CliRun, CoarseStepWarnsAndStillRuns) {
  Cli cli;
  const CommandResult r = cli.run(
      "--quiet --set generator.method=dryden-exact --set turbulence.model=dryden "
      "--set run.components=w --set run.dx_ft=400 --set run.length_ft=40000 "
      "--set run.realizations=16 -o " + cli.path("c.h5"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("warning: run.dx_ft = 400 ft is coarse"), std::string::npos) << r.output;
}

// The h5py snippet of docs/file-format.md, verbatim (python3-h5py comes with .ci/setup.sh).
constexpr const char* kReadmeSnippet = R"PY(import sys
import h5py
import numpy as np

with h5py.File(sys.argv[1], "r") as f:
    assert f.attrs["format"] == "gustmc-ensemble" and f.attrs["format_version"] == 1
    dx = f.attrs["dx_ft"]                                 # sample spacing [ft]
    first = f.attrs["first_realization"]
    for name in f.attrs["components"].split(","):
        d = f[name]                                       # float32 [realization, sample]
        x = d[:8, :]                                      # the first 8 realizations
        print(f"{name}: {d.shape[0]} realizations x {d.shape[1]} samples, "
              f"dx = {dx} ft, units {d.attrs['units']}, "
              f"sigma_hat = {d.attrs['sigma_hat']:.4g} (target {d.attrs['sigma_target']:.4g}), "
              f"rms of realization {first} = {np.sqrt(np.mean(x[0].astype(np.float64)**2)):.4g}")
)PY";

TEST(CliRun, FileFormatPythonSnippetReadsTheFile) {
  // Debian's python3-h5py is for /usr/bin/python3, which may not be the first python3 on PATH.
  std::string python;
  for (const char* p : {"python3", "/usr/bin/python3"})
    if (std::system((std::string(p) + " -c 'import h5py' >/dev/null 2>&1").c_str()) == 0) {
      python = p;
      break;
    }
  if (python.empty()) GTEST_SKIP() << "python3-h5py is not installed";
  Cli cli;
  ASSERT_EQ(cli.run(std::string(kPattern) + " --quiet -o " + cli.path("p.h5")).exit_code, 0);
  { std::ofstream(cli.logs / "read.py") << kReadmeSnippet; }
  const CommandResult r = test::run_command(
      python + " " + (cli.logs / "read.py") + " " + cli.path("p.h5"), cli.logs / "py.txt");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("u: 40 realizations x 100 samples, dx = 4.0 ft, units ft/s"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("v: 40 realizations"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace gustmc
