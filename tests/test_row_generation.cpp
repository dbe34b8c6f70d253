// generate_rows (row_generation.hpp): the rows are the generator's own values, transposed, whatever
// the range, the row stride or the components left out; bad destinations are named errors. And
// ensemble_provenance_attributes (provenance.hpp) carries the run's range and spec point.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "gustmc/dryden_ensemble.hpp"
#include "gustmc/ensemble_buffer.hpp"
#include "gustmc/error.hpp"
#include "gustmc/generator_factory.hpp"
#include "gustmc/mil_spec.hpp"
#include "gustmc/provenance.hpp"
#include "gustmc/row_generation.hpp"
#include "gustmc/run_config.hpp"
#include "gustmc/sos_ensemble.hpp"

namespace gustmc {
namespace {

std::unique_ptr<EnsembleGenerator> sos_plan() {
  TurbulenceInput in;
  in.probability = 1e-3;
  SosEnsembleConfig cfg;
  cfg.turbulence = turbulence_parameters(in);
  cfg.components = {Component::u, Component::w};
  cfg.grid = {4.0, 700};
  return std::make_unique<SosEnsemble>(cfg);
}

std::unique_ptr<EnsembleGenerator> dryden_plan() {
  TurbulenceInput in;
  in.model = Model::dryden;
  in.probability = 1e-3;
  DrydenEnsembleConfig cfg;
  cfg.turbulence = turbulence_parameters(in);
  cfg.components = {Component::u, Component::v, Component::w};
  cfg.grid = {2.0, 900};
  return std::make_unique<DrydenEnsemble>(cfg);
}

void expect_rows_equal_generate(const EnsembleGenerator& g, std::uint64_t first, std::int64_t count,
                                std::int64_t stride) {
  const std::size_t C = g.components().size();
  const std::int64_t N = g.samples();
  std::vector<std::vector<float>> rows(C, std::vector<float>(static_cast<std::size_t>(count * stride), -7.0f));
  RowDestinations dst;
  for (auto& r : rows) {
    dst.rows.push_back(r.data());
    dst.row_stride.push_back(stride);
  }
  generate_rows(g, 5, first, count, dst, 2);
  EnsembleBuffer ref(g, count);
  generate_parallel(g, 5, first, count, ref.view(), 1);
  for (std::size_t k = 0; k < C; ++k)
    for (std::int64_t i = 0; i < count; ++i) {
      for (std::int64_t n = 0; n < N; ++n) {
        const float a = rows[k][static_cast<std::size_t>(i * stride + n)];
        const float b = ref.at(g.components()[k], n, i);
        ASSERT_EQ(0, std::memcmp(&a, &b, sizeof a)) << "component " << k << " realization " << i
                                                    << " sample " << n;
      }
      for (std::int64_t n = N; n < stride; ++n)  // the gap between rows is left alone
        ASSERT_EQ(rows[k][static_cast<std::size_t>(i * stride + n)], -7.0f);
    }
}

TEST(RowGeneration, RowsAreTheGeneratorsValuesForSosAndDryden) {
  expect_rows_equal_generate(*sos_plan(), 0, 48, 700);
  expect_rows_equal_generate(*sos_plan(), 37, 53, 709);
  expect_rows_equal_generate(*dryden_plan(), 3, 21, 900);
  expect_rows_equal_generate(*dryden_plan(), 100, 70, 913);
}

TEST(RowGeneration, AnotherSeedGivesOtherRows) {
  const auto g = sos_plan();
  std::vector<float> a(16 * 700), b(16 * 700);
  generate_rows(*g, 1, 0, 16, {{a.data(), nullptr}, {700, 700}});
  generate_rows(*g, 2, 0, 16, {{b.data(), nullptr}, {700, 700}});
  EXPECT_NE(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(float)));
}

TEST(RowGeneration, BadDestinationsAreNamedErrors) {
  const auto g = sos_plan();
  std::vector<float> a(16 * 700);
  try {
    generate_rows(*g, 1, 0, 16, {{a.data()}, {700}});
    FAIL() << "one destination for two components was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "out");
  }
  try {
    generate_rows(*g, 1, 0, 16, {{a.data(), a.data()}, {700, 699}});
    FAIL() << "a row stride below the samples was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "out");
  }
  EXPECT_THROW(generate_rows(*g, 1, 0, 0, {{a.data(), nullptr}, {700, 700}}), Error);
}

TEST(RowGeneration, ProvenanceCarriesTheRunsRangeAndSpecPoint) {
  RunSettings s;
  s.set_assignment("run.length_ft=2000");
  s.set_assignment("run.components=u,w");
  RunConfig c = resolve_run_config(s);
  c.seed = 9;
  c.first_realization = 40;
  c.realizations = 12;
  const auto g = make_generator(c);
  auto find = [](const std::vector<Attribute>& v, const std::string& name) {
    for (const Attribute& a : v)
      if (a.name == name) return a.value;
    ADD_FAILURE() << name << " missing";
    return decltype(Attribute::value){};
  };
  const std::vector<Attribute> p = ensemble_provenance_attributes(c, *g, 12);
  EXPECT_EQ(std::get<std::int64_t>(find(p, "seed")), 9);
  EXPECT_EQ(std::get<std::int64_t>(find(p, "first_realization")), 40);
  EXPECT_EQ(std::get<std::int64_t>(find(p, "realizations")), 12);
  EXPECT_EQ(std::get<std::string>(find(p, "components")), "u,w");
  EXPECT_EQ(std::get<double>(find(p, "sigma_w_fps")), c.parameters.sigma_w_fps);
  const std::vector<Attribute> in = ensemble_input_attributes(c);
  for (const Attribute& a : in) EXPECT_NE(a.name.rfind("discrete_gust.", 0), 0u) << a.name;
  EXPECT_EQ(std::get<double>(find(in, "run.length_ft")), 2000.0);
}

}  // namespace
}  // namespace gustmc
