// The provenance a gustmc-ensemble file records at its root (docs/file-format.md), for callers that
// keep the histories in memory instead (the Python package's Plan.attributes).
#pragma once
#include <cstdint>
#include <vector>

#include "gustmc/generator.hpp"
#include "gustmc/run_config.hpp"

namespace gustmc {

/// The root attributes of the file `gustmc run` writes for `config` with `generator`, holding
/// `stored` realizations: gustmc version, git commit, components, sampling, the realization range,
/// seed, method, backend and the spec point (sigma, L), in the file's names and units. The
/// block and chunk attributes the writer adds after the run are not among them.
std::vector<Attribute> ensemble_provenance_attributes(const RunConfig& config,
                                                      const EnsembleGenerator& generator,
                                                      std::int64_t stored);

/// The run's inputs recorded beside them: every key given or defaulted, but the discrete-gust
/// job's (config.inputs without discrete_gust.*).
std::vector<Attribute> ensemble_input_attributes(const RunConfig& config);

}  // namespace gustmc
