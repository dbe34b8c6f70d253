// `gustmc run` configuration: keys, types, defaults, overrides, metric twins and every rejection.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "gustmc/error.hpp"
#include "gustmc/generator_factory.hpp"
#include "gustmc/run_config.hpp"
#include "gustmc/units.hpp"

namespace gustmc {
namespace {

RunConfig with(std::initializer_list<const char*> sets, const char* toml = nullptr) {
  RunSettings s;
  if (toml) s.merge_toml(toml, "test.toml");
  for (const char* a : sets) s.set_assignment(a);
  return resolve_run_config(s);
}

/// The message of the Error thrown by `f`, which must name `field`.
template <class F>
std::string error_of(F&& f, const std::string& field) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error for " << field;
  return {};
}

TEST(RunConfig, DefaultIsTheLoadsStudyEnsemble) {
  const RunConfig c = with({});
  EXPECT_EQ(c.turbulence.model, Model::von_karman);
  EXPECT_EQ(c.turbulence.altitude_ft, 5000.0);
  EXPECT_EQ(c.turbulence.airspeed_fps, 500.0);
  ASSERT_TRUE(c.turbulence.probability.has_value());
  EXPECT_EQ(*c.turbulence.probability, 1e-3);
  EXPECT_EQ(c.components.size(), 6u);
  EXPECT_EQ(c.realizations, 1000);
  EXPECT_EQ(c.grid.samples, 25000);  // 100,000 ft / 4 ft
  EXPECT_EQ(c.generator.tail, TailPolicy::upper_bound);
  EXPECT_DOUBLE_EQ(c.generator.omega_max_rad_per_ft, 3.141592653589793 / 8);  // pi / (2 Dx)
  EXPECT_EQ(c.output.compression, Compression::none);
  EXPECT_TRUE(c.output.fsync);
}

TEST(RunConfig, PrintedDefaultParsesBackToTheBuiltInJob) {
  RunSettings s;
  s.merge_toml(default_run_config_toml(), "default.toml");
  const RunConfig a = resolve_run_config(s), b = resolve_run_config(builtin_job_settings());
  ASSERT_EQ(a.inputs.size(), b.inputs.size());
  for (std::size_t i = 0; i < a.inputs.size(); ++i) {
    EXPECT_EQ(a.inputs[i].name, b.inputs[i].name);
    EXPECT_EQ(a.inputs[i].value, b.inputs[i].value) << a.inputs[i].name;
  }
}

TEST(RunConfig, TomlTablesDottedKeysAndSetOverrides) {
  const RunConfig c = with({"run.realizations=64", "generator.method=test-pattern",
                            "run.components=u,w", "turbulence.probability=1e-4"},
                           "turbulence.altitude_ft = 9000\n[run]\nrealizations = 10\nseed = 7\n"
                           "[output]\npath = 'x.h5'\n");
  EXPECT_EQ(c.realizations, 64);  // --set wins over the file
  EXPECT_EQ(c.seed, 7u);
  EXPECT_EQ(c.output.path, "x.h5");
  EXPECT_EQ(method_name(c.generator.method), "test-pattern");
  ASSERT_EQ(c.components.size(), 2u);
  EXPECT_EQ(c.components[0], Component::u);
  EXPECT_EQ(c.components[1], Component::w);
  EXPECT_EQ(c.turbulence.altitude_ft, 9000.0);
  EXPECT_EQ(*c.turbulence.probability, 1e-4);
  const RunConfig d = with({"run.components=[\"r\", \"u\"]"});
  EXPECT_EQ(d.components[0], Component::u);  // canonical order
  EXPECT_EQ(d.components[1], Component::r);
}

TEST(RunConfig, MetricTwinsConvert) {
  const RunConfig c = with({"turbulence.altitude_m=1000", "turbulence.airspeed_mps=100",
                            "run.dx_m=1", "run.length_m=3048"});
  EXPECT_NEAR(c.turbulence.altitude_ft, 1000 / 0.3048, 1e-9);
  EXPECT_NEAR(c.turbulence.airspeed_fps, 100 / 0.3048, 1e-9);
  EXPECT_NEAR(c.grid.dx_ft, 1 / 0.3048, 1e-12);
  EXPECT_EQ(c.grid.samples, 3048);
  const RunConfig t = with({"run.dt_s=0.02", "run.duration_s=10"});  // V = 500 ft/s
  EXPECT_DOUBLE_EQ(t.grid.dx_ft, 10.0);
  EXPECT_EQ(t.grid.samples, 500);
}

TEST(RunConfig, SigmaReplacesTheDefaultProbability) {
  const RunConfig c = with({"turbulence.sigma_fps=3"});
  EXPECT_FALSE(c.turbulence.probability.has_value());
  EXPECT_DOUBLE_EQ(c.parameters.sigma_w_fps, 3.0);
  const RunConfig m = with({"turbulence.sigma_mps=1"});
  EXPECT_NEAR(m.parameters.sigma_w_fps, 1 / 0.3048, 1e-12);
}

TEST(RunConfig, UnknownKeyNamesTheNearest) {
  RunSettings s;
  EXPECT_NE(error_of([&] { s.set_assignment("run.realisations=3"); }, "run.realisations")
                .find("did you mean 'run.realizations'"),
            std::string::npos);
  EXPECT_NE(error_of([&] { s.set_assignment("realizations=3"); }, "realizations")
                .find("'run.realizations'"),
            std::string::npos);
  EXPECT_NE(error_of([&] { s.merge_toml("[turbulance]\nmodel='dryden'\n", "f.toml"); },
                     "turbulance")
                .find("turbulence."),
            std::string::npos);
  EXPECT_EQ(nearest_config_key("output.pth"), "output.path");
  EXPECT_EQ(nearest_config_key("generator.methd"), "generator.method");
}

TEST(RunConfig, TypeErrors) {
  RunSettings s;
  error_of([&] { s.set_assignment("run.realizations=1.5"); }, "run.realizations");
  error_of([&] { s.set_assignment("run.realizations=many"); }, "run.realizations");
  error_of([&] { s.set_assignment("turbulence.altitude_ft=high"); }, "turbulence.altitude_ft");
  error_of([&] { s.set_assignment("output.fsync=maybe"); }, "output.fsync");
  error_of([&] { s.set_assignment("no-equals-sign"); }, "--set");
  error_of([&] { s.merge_toml("run.realizations = [1, 2]\n", "f.toml"); }, "run.realizations");
  error_of([&] { s.merge_toml("[run\n", "bad.toml"); }, "bad.toml");
  s.set_assignment("run.realizations=2e3");  // an integral float is an integer
  EXPECT_EQ(resolve_run_config(s).realizations, 2000);
}

TEST(RunConfig, UnknownValuesAndOutOfRangeNumbers) {
  struct Case {
    const char* set;
    const char* field;
  };
  const Case cases[] = {
      {"turbulence.model=karman", "turbulence.model"},
      {"turbulence.spec=mil-std", "turbulence.spec"},
      {"turbulence.vk_constant=pi", "turbulence.vk_constant"},
      {"generator.method=sos-magic", "generator.method"},
      {"generator.tail_policy=keep", "generator.tail_policy"},
      {"generator.precision=half", "generator.precision"},
      {"generator.fraction=0.9", "generator.fraction"},
      {"generator.terms=-1", "generator.terms"},
      {"output.compression=zstd", "output.compression"},
      {"output.deflate_level=12", "output.deflate_level"},
      {"output.chunk_mib=0", "output.chunk_mib"},
      {"run.components=u,x", "run.components"},
      {"run.components=u,u", "run.components"},
      {"run.dx_ft=-5", "run.dx_ft"},
      {"run.dx_ft=nan", "run.dx_ft"},
      {"run.length_ft=4", "run.length_ft"},
      {"run.realizations=0", "run.realizations"},
      {"run.seed=-1", "run.seed"},
      {"run.threads=-2", "run.threads"},
      {"turbulence.airspeed_fps=-1", "turbulence.airspeed_fps"},
      {"turbulence.probability=0.5", "turbulence.probability"},
  };
  for (const Case& c : cases) {
    const std::string msg = error_of([&] { with({c.set}); }, c.field);
    EXPECT_FALSE(msg.empty()) << c.set;
  }
  error_of([&] { with({"turbulence.altitude_ft=100", "turbulence.altitude_m=30"}); },
           "turbulence.altitude_m");
  error_of([&] { with({"run.dx_ft=1", "run.dt_s=0.01"}); }, "run.dt_s");
  error_of([&] { with({"turbulence.sigma_fps=3", "turbulence.probability=1e-3"}); },
           "turbulence.sigma_fps");
  error_of([&] { with({"generator.omega_max_rad_per_ft=-1"}); }, "generator.omega_max_rad_per_ft");
  // Every pair of keys that set the same quantity, in --set, in one file or across both.
  const std::vector<std::pair<const char*, const char*>> twins = {
      {"turbulence.altitude_ft=100", "turbulence.altitude_m=30"},
      {"turbulence.airspeed_fps=500", "turbulence.airspeed_mps=150"},
      {"turbulence.wingspan_ft=100", "turbulence.wingspan_m=30"},
      {"turbulence.sigma_fps=3", "turbulence.sigma_mps=1"},
      {"run.dx_ft=4", "run.dx_m=1"},
      {"run.length_ft=4000", "run.length_m=1000"},
      {"run.length_ft=4000", "run.duration_s=8"},
      {"generator.terms=50", "generator.fraction=0.02"},
      {"discrete_gust.gradients_ft=[30, 350]", "discrete_gust.gradient_count=5"}};
  for (const auto& [a, b] : twins) {
    const std::string field = std::string(b).substr(0, std::string(b).find('='));
    const std::string second = std::string(a).substr(0, std::string(a).find('='));
    try {
      with({a, b});
      ADD_FAILURE() << a << " with " << b << " accepted";
    } catch (const Error& e) {
      EXPECT_TRUE(e.field() == field || e.field() == second) << e.what();
      EXPECT_NE(std::string(e.what()).find("not both"), std::string::npos) << e.what();
    }
    // Dotted keys at the top of a file: one table, no redefinition (the parse itself is valid).
    const std::string both = std::string(a) + "\n" + b + "\n";
    try {
      with({}, both.c_str());
      ADD_FAILURE() << both << " accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("not both"), std::string::npos) << e.what();
    }
    const std::string first = std::string(a) + "\n";
    EXPECT_THROW(with({b}, first.c_str()), Error)
        << a << " in the file, " << b << " by --set";
  }
  EXPECT_NO_THROW(with({"generator.terms=0", "generator.fraction=0.02"}));  // 0: from fraction
  // first_realization past 2^48 - realizations (no signed overflow on the way: 2^63 - 16 + 1000).
  for (const char* f : {"run.first_realization=9223372036854775792", "run.first_realization=281474976710000"})
    EXPECT_NE(error_of([&] { with({f}); }, "run.first_realization").find("2^48"), std::string::npos);
  EXPECT_NO_THROW(with({"run.first_realization=281474976709656"}));  // 2^48 - 1000
  EXPECT_NE(error_of([&] { with({"turbulence.airspeed_fps=1e300"}); }, "turbulence.airspeed_fps")
                .find("(0, 10^4] ft/s"),
            std::string::npos);
}

// The Dryden recursions run in float32 (the EnsembleGenerator output type): float64 is refused
// by the factory under the key that asks for it.
TEST(RunConfig, DrydenRefusesFloat64) {
  const RunConfig c = with({"turbulence.model=dryden", "generator.method=dryden-exact",
                            "generator.precision=float64", "generator.vertical_tail_arm_ft=40",
                            "generator.horizontal_tail_arm_ft=30"});
  error_of([&] { (void)make_generator(c); }, "generator.precision");
}

TEST(RunConfig, RealizationRange) {
  EXPECT_EQ(parse_realization_range("10:30"), (std::pair<std::uint64_t, std::int64_t>{10, 20}));
  for (const char* bad : {"30:10", "5:5", "a:b", "10", "1:2:3", "-1:4", ":4"})
    error_of([&] { parse_realization_range(bad); }, "--realizations");
}

}  // namespace
}  // namespace gustmc
