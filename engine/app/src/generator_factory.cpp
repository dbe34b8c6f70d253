#include "gustmc/generator_factory.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numbers>

#include "gustmc/dryden_ensemble.hpp"
#include "gustmc/error.hpp"
#include "gustmc/pattern_ensemble.hpp"
#include "gustmc/sos_ensemble.hpp"
#include "gustmc/spectrum.hpp"

namespace gustmc {
namespace {

std::mutex backend_mutex;
std::shared_ptr<const DeviceBackend> registered_backend;

SegmentationOptions segmentation_options(const GeneratorSettings& g) {
  SegmentationOptions o;
  o.tail = g.tail;
  // terms = K: f = 1/(K+1) with drop-last (the top segment is discarded), 1/K otherwise.
  o.fraction = g.terms > 0 ? 1.0 / static_cast<double>(g.terms + (g.tail == TailPolicy::drop_last))
                           : g.fraction;
  if (g.omega_max_rad_per_ft > 0) o.omega_max_rad_per_ft = g.omega_max_rad_per_ft;
  o.psd_fraction = g.psd_fraction;
  o.rescale_to_full_variance = g.rescale;
  return o;
}

std::unique_ptr<EnsembleGenerator> sos_generator(const RunConfig& config, const MethodInfo& m) {
  const GeneratorSettings& g = config.generator;
  SosEnsembleConfig c;
  c.turbulence = config.parameters;
  c.components = config.components;
  c.segmentation = segmentation_options(g);
  c.grid = config.grid;
  c.kernel = m.sos_kernel;
  c.precision = g.precision;
  c.tolerance_rad = g.tolerance_rad;
  c.anchor_interval = static_cast<int>(g.anchor_interval);
  c.frequency_mode = g.frequency_mode;
  c.arch = g.arch;
  return std::make_unique<SosEnsemble>(c);
}

std::unique_ptr<EnsembleGenerator> filter_generator(const RunConfig& config, const MethodInfo& m) {
  const GeneratorSettings& g = config.generator;
  DrydenEnsembleConfig c;
  c.turbulence = config.parameters;
  c.components = config.components;
  c.filter = m.filter;
  c.rate_method = g.rate_method;
  c.signs = g.rate_signs;
  if (g.vertical_tail_arm_ft > 0) c.tail.vertical_arm_ft = g.vertical_tail_arm_ft;
  if (g.horizontal_tail_arm_ft > 0) c.tail.horizontal_arm_ft = g.horizontal_tail_arm_ft;
  c.tail.canard = g.canard;
  c.grid = config.grid;
  if (g.precision == SosPrecision::float64)
    throw Error(Errc::invalid_input, "generator.precision",
                "'float64' is not offered by the Dryden generators (auto | float32)");
  c.arch = g.arch;
  return std::make_unique<DrydenEnsemble>(c);
}

/// The CPU plan of config.generator.method.
std::unique_ptr<EnsembleGenerator> build_generator(const RunConfig& config) {
  const MethodInfo& m = method_info(config.generator.method);
  switch (m.family) {
    case MethodFamily::sum_of_sinusoids:
      return sos_generator(config, m);
    case MethodFamily::forming_filter:
      return filter_generator(config, m);
    case MethodFamily::test_pattern:
      break;
  }
  return std::make_unique<PatternEnsemble>(config.components, config.grid.samples,
                                           config.grid.dx_ft, 16, config.parameters);
}

/// generator.backend: the CPU plan, or the device generator built from it (auto: the device when
/// one is registered and present and the method is ported).
std::unique_ptr<EnsembleGenerator> on_backend(const RunConfig& config,
                                              std::unique_ptr<EnsembleGenerator> cpu) {
  const Backend b = config.generator.backend;
  if (b == Backend::cpu || config.generator.method == Method::test_pattern) return cpu;
  const std::shared_ptr<const DeviceBackend> device = device_backend();
  if (!device) {
    if (b == Backend::automatic) return cpu;
    throw Error(Errc::invalid_input, "generator.backend",
                "cuda is unavailable: this program has no device backend (built without "
                "gustmc::cuda, or it was not registered)");
  }
  if (b == Backend::automatic && !device->available()) return cpu;
  std::shared_ptr<const EnsembleGenerator> shared(std::move(cpu));
  try {
    return device->make_generator(shared);
  } catch (const Error&) {
    if (b == Backend::cuda) throw;
    // auto: the method has no device port; the CPU plan (rebuilt: the shared one is const)
    return build_generator(config);
  }
}

/// The plans name their own option fields; rethrows `e` under the `gustmc run` key that sets it.
[[noreturn]] void rethrow_under_config_key(const Error& e) {
  static const std::pair<const char*, const char*> keys[] = {
      {"generator.filter", "generator.method"},
      {"generator.kernel", "generator.method"},
      {"generator.tail.vertical_arm_ft", "generator.vertical_tail_arm_ft"},
      {"generator.tail.horizontal_arm_ft", "generator.horizontal_tail_arm_ft"},
      {"generator.dx_ft", "run.dx_ft"},
      {"generator.dt_s", "run.dt_s"},
      {"generator.n_samples", "run.length_ft"},
      {"generator.samples", "run.length_ft"},
      {"generator.components", "run.components"},
      {"generator.rescale_to_full_variance", "generator.rescale"},
  };
  for (const auto& [plan_field, key] : keys)
    if (e.field() == plan_field) {
      std::string msg = e.what();
      msg = msg.substr(std::min(msg.size(), e.field().size() + 2));  // drop "<field>: "
      if (std::string_view(key).find("tail_arm") != std::string_view::npos)
        msg = "not set: q, r by differences (Beal Eqs. 45-46) need the c.g.-to-tail distance "
              "[ft], > 0; or set generator.rate_method = \"filter\"";
      throw Error(e.code(), key, msg);
    }
  throw e;
}

}  // namespace

void set_device_backend(std::shared_ptr<const DeviceBackend> backend) {
  std::lock_guard lock(backend_mutex);
  registered_backend = std::move(backend);
}

std::shared_ptr<const DeviceBackend> device_backend() {
  std::lock_guard lock(backend_mutex);
  return registered_backend;
}

std::unique_ptr<EnsembleGenerator> make_generator(const RunConfig& config) {
  try {
    return on_backend(config, build_generator(config));
  } catch (const Error& e) {
    rethrow_under_config_key(e);
  }
}

std::unique_ptr<EnsembleGenerator> make_cpu_generator(const RunConfig& config) {
  RunConfig cpu = config;
  cpu.generator.backend = Backend::cpu;
  cpu.generator.arch.reset();
  try {
    return build_generator(cpu);
  } catch (const Error& e) {
    rethrow_under_config_key(e);
  }
}

EnsembleDescription describe_ensemble(const RunConfig& config) {
  return make_cpu_generator(config)->description();
}

std::optional<LoadsModel> make_loads_model(const RunConfig& config) {
  if (config.loads.model == LoadsModelKind::none) return std::nullopt;
  return make_loads_model(config.loads, describe_ensemble(config));
}

double target_sigma(const RunConfig& config, Component c) {
  if (config.generator.method == Method::test_pattern) return 1.0 / std::sqrt(12.0);
  return std::sqrt(ComponentSpectrum::make(c, config.parameters).variance());
}

int sos_term_count(const RunConfig& config) {
  return retained_term_count(segmentation_options(config.generator));
}

std::vector<std::string> resolution_warnings(const RunConfig& config) {
  std::vector<std::string> out;
  const TurbulenceParameters& tp = config.parameters;
  const double dx = config.grid.dx_ft;
  // The smallest scale the requested components depend on (p, q, r follow w and v).
  double L_min = INFINITY;
  for (Component c : config.components) {
    switch (c) {
      case Component::u: L_min = std::min(L_min, tp.L_u_8785c_ft()); break;
      case Component::v: case Component::r: L_min = std::min(L_min, tp.L_v_8785c_ft()); break;
      default: L_min = std::min(L_min, tp.L_w_8785c_ft()); break;
    }
  }
  if (dx >= L_min)
    throw Error(Errc::invalid_input, "run.dx_ft",
                format_number(dx) + " ft is outside (0, L = " + format_number(L_min) +
                    " ft): the step does not resolve the spectrum");
  if (config.generator.method == Method::test_pattern) return out;
  if (is_forming_filter(config.generator.method) && dx > 0.1 * L_min)
    out.push_back("run.dx_ft = " + format_number(dx) + " ft is coarse for L = " +
                  format_number(L_min) + " ft: the discrete filters assume Dx << L (Dx <= L/10)");
  // Power above the Nyquist frequency pi/Dx is either lost (filters) or aliased (SoS terms). The
  // threshold is 5 %: q and r spectra fall only as Omega^-5/3, so a few % above Nyquist is what a
  // practical Dx gives (3.9 % for q at Dx = 4 ft, b = 100 ft).
  const double omega_nyquist = std::numbers::pi / dx;  // rad/ft
  for (Component c : config.components) {
    const ComponentSpectrum s = ComponentSpectrum::make(c, tp);
    const double above = 1.0 - s.cumulative(omega_nyquist) / s.variance();
    if (above > 0.05)
      out.push_back("run.dx_ft = " + format_number(dx) + " ft: " +
                    format_number(std::round(1000 * above) / 10) + " % of the " +
                    std::string(component_name(c)) + " variance lies above the Nyquist frequency " +
                    format_number(omega_nyquist) + " rad/ft (refine Dx)");
  }
  return out;
}

}  // namespace gustmc
