// From a RunConfig to a generator: the plan of `generator.method` (through the method registry),
// on the backend `generator.backend` asks for (the CPU, or a registered DeviceBackend), and the
// checks that need both the spectrum and the step (Dx coarse for L).
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gustmc/device_backend.hpp"
#include "gustmc/generator.hpp"
#include "gustmc/loads_model.hpp"
#include "gustmc/run_config.hpp"

namespace gustmc {

/// Registers the device backend that generator.backend = cuda / auto selects (nullptr: none). A
/// program that links gustmc::cuda calls set_device_backend(cuda_backend()) once at start-up.
void set_device_backend(std::shared_ptr<const DeviceBackend> backend);
/// The registered device backend, or nullptr.
std::shared_ptr<const DeviceBackend> device_backend();

/// Builds the plan for `config` on its backend (validates the generator parameters; throws Error
/// naming the key).
std::unique_ptr<EnsembleGenerator> make_generator(const RunConfig& config);
/// The plan on the CPU with the default arch, whatever config.generator.backend and .arch say:
/// what a stored file's data were made by (the analysis of `gustmc analyze`).
std::unique_ptr<EnsembleGenerator> make_cpu_generator(const RunConfig& config);

/// What the generator of `config` makes (make_cpu_generator(config)->description()).
EnsembleDescription describe_ensemble(const RunConfig& config);
/// The loads model of a run: make_loads_model(config.loads, describe_ensemble(config)).
std::optional<LoadsModel> make_loads_model(const RunConfig& config);

/// Warnings for steps that do not resolve the spectrum: the fraction of each component's variance
/// above the Nyquist frequency pi / Dx (it aliases into the band), and Dx against the scale length
/// L for the filter methods (Beal's discrete filters assume Dx << L).
std::vector<std::string> resolution_warnings(const RunConfig& config);
/// The sum-of-sinusoids terms K per component that `config.generator` asks for (generator.terms,
/// or from generator.fraction and the tail policy), without building the plan.
int sos_term_count(const RunConfig& config);

/// The standard deviation the spectrum of `c` specifies (sqrt of its variance; rad/s for p, q, r).
double target_sigma(const RunConfig& config, Component c);

}  // namespace gustmc
