// The root attributes of a gustmc-ensemble file (provenance.hpp), as docs/file-format.md lists them.
#include "gustmc/provenance.hpp"

#include <string>

#include "gustmc/version.hpp"

namespace gustmc {

std::vector<Attribute> ensemble_provenance_attributes(const RunConfig& config,
                                                      const EnsembleGenerator& generator,
                                                      std::int64_t stored) {
  const TurbulenceParameters& tp = config.parameters;
  std::string comps;
  for (Component c : generator.components()) {
    if (!comps.empty()) comps += ',';
    comps += component_name(c);
  }
  return {
      {"gustmc_version", std::string(version_string)},
      {"git_commit", std::string(git_commit)},
      {"components", comps},
      {"samples", generator.samples()},
      {"realizations", stored},                   // rows of the datasets
      {"run_realizations", config.realizations},  // realizations generated (and analysed)
      {"first_realization", static_cast<std::int64_t>(config.first_realization)},
      {"seed", static_cast<std::int64_t>(config.seed)},
      {"dx_ft", generator.dx_ft()},
      {"dt_s", generator.dx_ft() / tp.airspeed_fps},
      {"method", std::string(method_name(generator.method()))},
      {"backend", generator.backend()},
      {"model", std::string(model_name(tp.model))},
      {"spec", std::string(spec_name(tp.spec))},
      {"regime", std::string(regime_name(tp.regime))},
      {"altitude_ft", tp.altitude_ft},
      {"airspeed_fps", tp.airspeed_fps},
      {"wingspan_ft", tp.wingspan_ft},
      {"sigma_u_fps", tp.sigma_u_fps},
      {"sigma_v_fps", tp.sigma_v_fps},
      {"sigma_w_fps", tp.sigma_w_fps},
      {"L_u_ft", tp.L_u_ft},
      {"L_v_ft", tp.L_v_ft},
      {"L_w_ft", tp.L_w_ft},
      {"vk_a_over_L", von_karman_a_over_L(tp.vk_constant)},
      {"layout", std::string("one float32 dataset per component, [realization][sample]; sample n "
                             "is at x = n dx_ft along the path; realization i of the file is "
                             "realization first_realization + i of the ensemble")},
  };
}

std::vector<Attribute> ensemble_input_attributes(const RunConfig& config) {
  std::vector<Attribute> out;
  for (const Attribute& a : config.inputs)
    if (a.name.rfind("discrete_gust.", 0) != 0) out.push_back(a);
  return out;
}

}  // namespace gustmc
