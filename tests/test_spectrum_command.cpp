// `gustmc spectrum` end to end: the CSV segment table and its bad-input messages.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

namespace {

struct Result {
  int status;
  std::string out;  // stdout and stderr together
};

// Runs gustmc; stderr is merged into the captured text unless `stdout_only`.
Result run(const std::string& args, bool stdout_only = false) {
  const char* dir = std::getenv("GUSTMC_BINARY_DIR");
  const std::string exe = std::string(dir ? dir : ".") + "/gustmc";
  const std::string cmd = exe + " " + args + (stdout_only ? " 2>/dev/null" : " 2>&1");
  Result r{0, {}};
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return {-1, "popen failed"};
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), p)) r.out += buf.data();
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line.find(',') == std::string::npos) continue;
    std::vector<std::string> cells;
    std::istringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

}  // namespace

TEST(SpectrumCommand, WritesTheSegmentTable) {
  const Result r = run("spectrum --model von-karman --altitude 5000 --probability 1e-3 --csv -");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto rows = csv_rows(run("spectrum --model von-karman --altitude 5000 --probability 1e-3 "
                                 "--csv -", true).out);
  ASSERT_FALSE(rows.empty());
  const std::vector<std::string> header{"component", "segment", "omega_lo", "omega_hi",
                                        "omega_centroid", "amplitude", "power"};
  EXPECT_EQ(rows[0], header);
  ASSERT_EQ(rows.size(), 1u + 4u * 99u) << "u, v, w, p with 99 retained segments each";
  // sigma = 10.433 ft/s at 5000 ft, 1e-3 (MIL-F-8785C Fig. 7): A = sigma sqrt(2 f) = 1.47549 ft/s
  // (with the spec's 1.339 the spectrum's variance is sigma^2 (1 - 1.1e-5)).
  const double sigma = 10.6 - 0.5 / 3.0;
  const double A = std::stod(rows[1][5]);
  EXPECT_NEAR(A, sigma * std::sqrt(0.02 * (1 - 1.0993976639e-5)), 1e-9);
  double prev_hi = 0;
  for (std::size_t i = 1; i < 100; ++i) {
    EXPECT_EQ(rows[i][0], "u");
    EXPECT_EQ(std::stoi(rows[i][1]), int(i - 1));
    EXPECT_DOUBLE_EQ(std::stod(rows[i][2]), prev_hi);
    prev_hi = std::stod(rows[i][3]);
    EXPECT_LT(std::stod(rows[i][2]), std::stod(rows[i][4]));
    EXPECT_LT(std::stod(rows[i][4]), std::stod(rows[i][3]));
  }
  EXPECT_EQ(rows[100][0], "v");
  EXPECT_NE(r.out.find("sigma_u = 10.4333"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("L_u = 2500.00"), std::string::npos) << r.out;
}

TEST(SpectrumCommand, ReportsTailPolicies) {
  const Result r = run("spectrum --model dryden --altitude 500 --w20 30 --omega-max 0.05 "
                       "--components w");
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* p : {"drop-last", "upper-bound", "psd-fraction"})
    EXPECT_NE(r.out.find(p), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1.0000%"), std::string::npos) << "drop-last loses f = 1 %\n" << r.out;
}

TEST(SpectrumCommand, MetricInputs) {
  const Result a = run("spectrum --altitude-m 1524 --probability 1e-3 --components u --csv -", true);
  const Result b = run("spectrum --altitude 5000 --probability 1e-3 --components u --csv -", true);
  ASSERT_EQ(a.status, 0) << a.out;
  EXPECT_EQ(csv_rows(a.out), csv_rows(b.out)) << "1524 m = 5000 ft exactly";
}

TEST(SpectrumCommand, BadInputNamesTheFieldAndExitsNonZero) {
  struct Bad {
    const char* args;
    const char* expect;
  };
  for (const Bad& b : {Bad{"spectrum --altitude -5", "turbulence.altitude_ft: -5 is outside [0, 80000] ft"},
                       Bad{"spectrum --airspeed 0", "turbulence.airspeed_fps: 0 is outside (0, 10^4] ft/s"},
                       Bad{"spectrum --probability 3e-3", "turbulence.probability: 0.003 is not a MIL-F-8785C exceedance level"},
                       Bad{"spectrum --model karman", "--model: unknown model 'karman' (allowed: dryden, von-karman)"},
                       Bad{"spectrum --fraction 0.3", "generator.fraction"},
                       Bad{"spectrum --tail upper-bound", "--omega-max: required by --tail upper-bound"},
                       Bad{"spectrum --components x", "unknown component 'x' (allowed: u, v, w, p, q, r)"},
                       Bad{"spectrum --components u u", "--components: 'u' is given twice"},
                       Bad{"spectrum --altitude nan", "turbulence.altitude_ft"}}) {
    const Result r = run(b.args);
    EXPECT_NE(r.status, 0) << b.args;
    EXPECT_NE(r.out.find(b.expect), std::string::npos) << b.args << "\n" << r.out;
  }
}
