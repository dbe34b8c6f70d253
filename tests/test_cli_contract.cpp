// The command-line contract: exit codes of malformed command lines, the listings at the top level
// and under `run`, --set values read the same way for every key, and the defaults that pick a
// method and a loads model (none unless asked for; the built-in job names its 747).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <hdf5.h>

#include "ensemble_h5.hpp"
#include "gustmc/analyze_job.hpp"
#include "gustmc/error.hpp"
#include "gustmc/method.hpp"
#include "gustmc/run_config.hpp"

namespace gustmc {
namespace {

using test::CommandResult;
using test::H5File;
using test::TempDir;

struct Cli {
  TempDir out, logs;
  CommandResult gustmc(const std::string& args) {
    return test::run_command(test::gustmc_binary() + " " + args, logs / "log.txt");
  }
};

TEST(CliContract, MalformedCommandLinesExitTwo) {
  Cli cli;
  for (const char* args : {"run --no-such-flag", "run --set", "no-such-command", "",
                           "run --realizations", "spectrum --bogus 3", "analyze"}) {
    const CommandResult r = cli.gustmc(args);
    EXPECT_EQ(r.exit_code, 2) << "gustmc " << args << "\n" << r.output;
    EXPECT_FALSE(r.output.empty()) << args;
  }
  EXPECT_NE(cli.gustmc("").output.find("a subcommand is required"), std::string::npos);
  EXPECT_EQ(cli.gustmc("--help").exit_code, 0);
  EXPECT_EQ(cli.gustmc("run --help").exit_code, 0);
  EXPECT_EQ(cli.gustmc("--version").exit_code, 0);
}

TEST(CliContract, ListingsAtTheTopLevelAreThoseOfRun) {
  Cli cli;
  for (const char* flag : {"--print-default", "--list-keys", "--list-methods"}) {
    const CommandResult top = cli.gustmc(flag), run = cli.gustmc(std::string("run ") + flag);
    EXPECT_EQ(top.exit_code, 0) << flag << "\n" << top.output;
    EXPECT_EQ(run.exit_code, 0) << flag;
    EXPECT_EQ(top.output, run.output) << flag;
    EXPECT_GT(top.output.size(), 100u) << flag;
  }
}

// One line per public method: its name, the model it realizes, what it is; its error bound.
TEST(CliContract, ListMethodsIsOneLinePerPublicMethod) {
  Cli cli;
  const CommandResult r = cli.gustmc("--list-methods");
  ASSERT_EQ(r.exit_code, 0);
  std::istringstream in(r.output);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  std::size_t shown = 0;
  for (const MethodInfo& m : method_registry) {
    const std::string name(m.name);
    std::size_t found = 0;
    for (const std::string& line : lines) {
      if (line.rfind(name + " ", 0) != 0) continue;
      ++found;
      EXPECT_NE(line.find(std::string(m.error_bound)), std::string::npos) << line;
      EXPECT_NE(line.find(!m.model ? " any " : *m.model == Model::dryden ? " dryden " : " von-karman "),
                std::string::npos)
          << line;
    }
    EXPECT_EQ(found, m.internal ? 0u : 1u) << name;
    shown += found;
  }
  EXPECT_EQ(lines.size(), shown) << r.output;
  EXPECT_EQ(r.output.find("test-pattern"), std::string::npos);
}

RunSettings assigned(std::initializer_list<const char*> sets) {
  RunSettings s;
  for (const char* a : sets) s.set_assignment(a);
  return s;
}

template <class T>
T value(const RunSettings& s, const char* key) {
  return std::get<T>(s.values().at(key));
}

// A list key takes "a,b", "[a, b]" and TOML arrays alike, bare words or quoted, strings or numbers.
TEST(CliContract, SetReadsListsTheSameWayForEveryKey) {
  using Strings = std::vector<std::string>;
  using Numbers = std::vector<double>;
  for (const char* a : {"loads.outputs=[nz_wing]", "loads.outputs=nz_wing", "loads.outputs=['nz_wing']",
                        "loads.outputs=[\"nz_wing\"]"})
    EXPECT_EQ(value<Strings>(assigned({a}), "loads.outputs"), Strings{"nz_wing"}) << a;
  for (const char* a : {"loads.outputs=[nz, theta]", "loads.outputs=nz,theta", "loads.outputs=nz, theta"})
    EXPECT_EQ(value<Strings>(assigned({a}), "loads.outputs"), (Strings{"nz", "theta"})) << a;
  for (const char* a : {"loads.denominator=1,2.5,3", "loads.denominator=[1, 2.5, 3]",
                        "loads.denominator=[1,2.5,3]"})
    EXPECT_EQ(value<Numbers>(assigned({a}), "loads.denominator"), (Numbers{1, 2.5, 3})) << a;
  EXPECT_EQ(value<Numbers>(assigned({"analysis.levels_sigma=2"}), "analysis.levels_sigma"), Numbers{2});
  EXPECT_EQ(value<Strings>(assigned({"run.components=[u, w]"}), "run.components"), (Strings{"u", "w"}));
  // A string key takes the text as written (a path with commas or brackets stays one string).
  EXPECT_EQ(value<std::string>(assigned({"output.path=a,b[1].h5"}), "output.path"), "a,b[1].h5");
  EXPECT_EQ(value<std::string>(assigned({"output.path='x y.h5'"}), "output.path"), "x y.h5");
  // Each error names the key.
  for (const auto& [a, key] : std::vector<std::pair<const char*, const char*>>{
           {"loads.denominator=1,x,3", "loads.denominator"},
           {"loads.denominator=[1, x]", "loads.denominator"},
           {"run.realizations=[1, 2]", "run.realizations"},
           {"output.path='unterminated", "output.path"},
           {"run.realisations=3", "run.realisations"}}) {
    try {
      (void)assigned({a});
      ADD_FAILURE() << a;
    } catch (const Error& e) {
      EXPECT_EQ(e.field(), key) << a << ": " << e.what();
    }
  }
}

// No loads model unless asked; the built-in job asks for the 747 and says so.
TEST(CliContract, LoadsModelOnlyWhenAsked) {
  EXPECT_EQ(resolve_run_config(RunSettings{}).loads.model, LoadsModelKind::none);
  EXPECT_EQ(resolve_run_config(builtin_job_settings()).loads.model, LoadsModelKind::example_747);
  const std::string printed = default_run_config_toml();
  EXPECT_NE(printed.find("model = \"example-747\""), std::string::npos);
  RunSettings from_print;
  from_print.merge_toml(printed, "default.toml");
  EXPECT_EQ(resolve_run_config(from_print).loads.model, LoadsModelKind::example_747);
  // "auto" is no longer a value.
  RunSettings s;
  s.set("loads.model", std::string("auto"));
  try {
    (void)resolve_run_config(s);
    ADD_FAILURE() << "auto accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "loads.model");
  }
}

// turbulence.model = dryden selects the exact Dryden filters unless a method is given, and the
// file records the method that ran.
TEST(CliContract, DrydenTurbulenceGetsTheExactFilters) {
  RunSettings s;
  s.set("turbulence.model", std::string("dryden"));
  s.set("generator.vertical_tail_arm_ft", 40.0);
  s.set("generator.horizontal_tail_arm_ft", 30.0);
  const RunConfig c = resolve_run_config(s);
  EXPECT_EQ(c.generator.method, Method::dryden_exact);
  bool recorded = false;
  for (const Attribute& a : c.inputs)
    if (a.name == "generator.method") recorded = std::get<std::string>(a.value) == "dryden-exact";
  EXPECT_TRUE(recorded);
  s.set("generator.method", std::string("sos-reinsch"));
  EXPECT_EQ(resolve_run_config(s).generator.method, Method::sos_reinsch);
  EXPECT_EQ(resolve_run_config(RunSettings{}).generator.method, Method::sos_reinsch);  // von Karman

  Cli cli;
  { std::ofstream(cli.logs / "d.toml") << "[turbulence]\nmodel = 'dryden'\n[run]\nrealizations = 4\n"
                                           "length_ft = 4000\n[generator]\nvertical_tail_arm_ft = 40\n"
                                           "horizontal_tail_arm_ft = 30\n"; }
  const CommandResult r = cli.gustmc("run " + cli.logs / "d.toml" + " --quiet -o " + cli.out / "d.h5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  H5File f(cli.out / "d.h5");
  EXPECT_EQ(f.attr_string("/", "method"), "dryden-exact");
  ASSERT_TRUE(f.has_link("analysis"));
  EXPECT_FALSE(f.has_link("analysis/loads"));  // a file without loads.model attaches none
}

// Files written while loads.model = "auto" existed record it; gustmc analyze reads it by the rule
// it stood for (the example 747 where w came from a spectrum), and refuses it nowhere else.
TEST(CliContract, RecordedAutoLoadsModelIsReadByItsRule) {
  Cli cli;
  const std::string path = cli.out / "old.h5";
  const CommandResult r = cli.gustmc("run --quiet --set run.components=u,w --set run.realizations=16 "
                                     "--set run.length_ft=20000 --set analysis.enabled=false -o " + path);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  {  // rewrite the recorded loads.model as such a file holds it
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    ASSERT_GE(H5Adelete(f, "loads.model"), 0);
    const hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, H5T_VARIABLE);
    H5Tset_cset(t, H5T_CSET_UTF8);
    const hid_t sp = H5Screate(H5S_SCALAR);
    const hid_t a = H5Acreate2(f, "loads.model", t, sp, H5P_DEFAULT, H5P_DEFAULT);
    const char* value = "auto";
    ASSERT_GE(H5Awrite(a, t, &value), 0);
    H5Aclose(a);
    H5Sclose(sp);
    H5Tclose(t);
    H5Fclose(f);
  }
  EXPECT_EQ(H5File(path).attr_string("/", "loads.model"), "auto");
  const FileAnalysis fa = analyze_ensemble(path, AnalyzeOptions{});
  EXPECT_EQ(fa.config.loads.model, LoadsModelKind::example_747);
  EXPECT_FALSE(fa.results.loads.empty());
}

}  // namespace
}  // namespace gustmc
