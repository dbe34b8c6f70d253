#include "gustmc/ensemble_config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>

#include "gustmc/cuda_generator.hpp"
#include "gustmc/error.hpp"
#include "gustmc/spectrum.hpp"
// The generator plans are wired in when their headers exist in this checkout.
#if __has_include("gustmc/sos_ensemble.hpp")
#include "gustmc/sos_ensemble.hpp"
#define GUSTMC_HAVE_SOS 1
#endif
#if __has_include("gustmc/dryden_ensemble.hpp")
#include "gustmc/dryden_ensemble.hpp"
#define GUSTMC_HAVE_DRYDEN 1
#endif

namespace gustmc {

void PatternEnsemble::generate(std::uint64_t seed, std::uint64_t first, std::int64_t count,
                               const BatchView<float>& out) const {
  // Checks the engine's side of the EnsembleGenerator contract (a real plan assumes it).
  if (count % lane_multiple_ != 0 || out.ld % lane_multiple_ != 0 || out.n_samples != samples_)
    throw std::logic_error("PatternEnsemble: count/ld not padded to the lane multiple");
  for (Component c : components_) {
    float* p = out[c];
    if (!p || reinterpret_cast<std::uintptr_t>(p) % 64 != 0)
      throw std::logic_error("PatternEnsemble: component buffer missing or not 64-byte aligned");
    for (std::int64_t n = 0; n < samples_; ++n)
      for (std::int64_t r = 0; r < count; ++r)
        p[n * out.ld + r] = pattern_value(seed, c, first + static_cast<std::uint64_t>(r), n);
  }
}

std::vector<Attribute> PatternEnsemble::attributes() const {
  return {{"method", std::string("test-pattern")},
          {"pattern", std::string("splitmix64(seed, component, realization, sample) -> U[-0.5, 0.5)")}};
}

namespace {

#ifdef GUSTMC_HAVE_SOS
/// "sos-<kernel>" for every SoS kernel, plus "sos-beal" for Beal's small-angle scheme.
std::string sos_kernel_of(const std::string& method) {
  if (method == "sos-beal") return "beal-small-angle";
  if (method.rfind("sos-", 0) != 0) return {};
  const std::string k = method.substr(4);
  for (const std::string& name : sos_kernel_names())
    if (name == k) return k;
  return {};
}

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
#endif

#ifdef GUSTMC_HAVE_DRYDEN
/// "dryden-beal", "dryden-exact", "vk-rational" (also "dryden-vk-rational") -> filter name.
std::string dryden_filter_of(const std::string& method) {
  std::string f = method;
  if (f.rfind("dryden-", 0) == 0) f = f.substr(7);
  else if (f != "vk-rational") return {};
  for (const std::string& name : dryden_filter_names())
    if (name == f) return f;
  return {};
}
#endif

}  // namespace

std::vector<std::string> generator_methods() {
  std::vector<std::string> m;
#ifdef GUSTMC_HAVE_SOS
  for (const std::string& k : sos_kernel_names()) m.push_back("sos-" + k);
  m.push_back("sos-beal");
#endif
#ifdef GUSTMC_HAVE_DRYDEN
  for (const std::string& f : dryden_filter_names())
    m.push_back(f.rfind("vk-", 0) == 0 ? f : "dryden-" + f);
  m.push_back("dryden-vk-rational");
#endif
  m.push_back("test-pattern");
  return m;
}

namespace {
std::unique_ptr<EnsembleGenerator> build_generator(const RunConfig& config);
}  // namespace

namespace {
/// generator.backend: the CPU plan, or the CUDA generator built from it (auto: the GPU when one is
/// present and the method is ported).
std::unique_ptr<EnsembleGenerator> on_backend(const RunConfig& config,
                                              std::unique_ptr<EnsembleGenerator> cpu) {
  const std::string& b = config.generator.backend;
  if (b == "cpu" || config.generator.method == "test-pattern") return cpu;
  if (b == "auto" && !cuda_backend_available()) return cpu;
  std::shared_ptr<const EnsembleGenerator> shared(std::move(cpu));
  try {
    return make_cuda_generator(shared);
  } catch (const Error&) {
    if (b == "cuda") throw;
    // auto: the method has no CUDA port; the CPU plan (rebuilt: the shared one is const)
    return build_generator(config);
  }
}
}  // namespace

std::unique_ptr<EnsembleGenerator> make_generator(const RunConfig& config) {
  try {
    return on_backend(config, build_generator(config));
  } catch (const Error& e) {
    // The plans name their own option fields; report the `gustmc run` key that sets each.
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
    throw;
  }
}

namespace {
std::unique_ptr<EnsembleGenerator> build_generator(const RunConfig& config) {
  const GeneratorSettings& g = config.generator;
  if (g.method == "test-pattern")
    return std::make_unique<PatternEnsemble>(config.components, config.samples, config.dx_ft);
#ifdef GUSTMC_HAVE_SOS
  if (const std::string kernel = sos_kernel_of(g.method); !kernel.empty()) {
    SosEnsembleConfig c;
    c.turbulence = config.parameters;
    c.components = config.components;
    c.segmentation = segmentation_options(g);
    c.dx_ft = config.dx_ft;
    c.n_samples = config.samples;
    c.kernel = kernel;
    c.precision = g.precision == "float32" ? "float" : g.precision == "float64" ? "double" : "";
    c.tolerance_rad = g.tolerance_rad;
    c.anchor_interval = static_cast<int>(g.anchor_interval);
    c.frequency_mode = g.frequency_mode;
    c.arch = g.arch == "auto" ? "" : g.arch;
    return std::make_unique<SosEnsemble>(c);
  }
#endif
#ifdef GUSTMC_HAVE_DRYDEN
  if (const std::string filter = dryden_filter_of(g.method); !filter.empty()) {
    DrydenEnsembleConfig c;
    c.turbulence = config.parameters;
    c.components = config.components;
    c.filter = parse_dryden_filter(filter, "generator.method");
    c.rate_method = parse_rate_method(g.rate_method, "generator.rate_method");
    c.signs = parse_rate_signs(g.rate_signs, "generator.rate_signs");
    if (g.vertical_tail_arm_ft > 0) c.tail.vertical_arm_ft = g.vertical_tail_arm_ft;
    if (g.horizontal_tail_arm_ft > 0) c.tail.horizontal_arm_ft = g.horizontal_tail_arm_ft;
    c.tail.canard = g.canard;
    c.dx_ft = config.dx_ft;
    c.n_samples = config.samples;
    if (g.precision == "float64")
      throw Error(Errc::invalid_input, "generator.precision",
                  "'float64' is not offered by the Dryden generators (auto | float32)");
    if (g.arch != "auto") c.arch = kernels::parse_cpu_arch(g.arch);
    return std::make_unique<DrydenEnsemble>(c);
  }
#endif
  throw Error(Errc::invalid_input, "generator.method",
              "'" + g.method + "' is not available in this build");
}
}  // namespace

double target_sigma(const RunConfig& config, Component c) {
  if (config.generator.method == "test-pattern") return 1.0 / std::sqrt(12.0);
  return std::sqrt(ComponentSpectrum::make(c, config.parameters).variance());
}

std::vector<std::string> resolution_warnings(const RunConfig& config) {
  std::vector<std::string> out;
  const TurbulenceParameters& tp = config.parameters;
  // The smallest scale the requested components depend on (p, q, r follow w and v).
  double L_min = INFINITY;
  for (Component c : config.components) {
    switch (c) {
      case Component::u: L_min = std::min(L_min, tp.L_u_8785c_ft()); break;
      case Component::v: case Component::r: L_min = std::min(L_min, tp.L_v_8785c_ft()); break;
      default: L_min = std::min(L_min, tp.L_w_8785c_ft()); break;
    }
  }
  if (config.dx_ft >= L_min)
    throw Error(Errc::invalid_input, "run.dx_ft",
                format_number(config.dx_ft) + " ft is outside (0, L = " + format_number(L_min) +
                    " ft): the step does not resolve the spectrum");
  if (config.generator.method == "test-pattern") return out;
  const bool filter = config.generator.method.rfind("dryden", 0) == 0 ||
                      config.generator.method.rfind("vk-", 0) == 0;
  if (filter && config.dx_ft > 0.1 * L_min)
    out.push_back("run.dx_ft = " + format_number(config.dx_ft) + " ft is coarse for L = " +
                  format_number(L_min) + " ft: the discrete filters assume Dx << L (Dx <= L/10)");
  // Power above the Nyquist frequency pi/Dx is either lost (filters) or aliased (SoS terms). The
  // threshold is 5 %: q and r spectra fall only as Omega^-5/3, so a few % above Nyquist is what a
  // practical Dx gives (3.9 % for q at Dx = 4 ft, b = 100 ft).
  const double omega_nyquist = std::numbers::pi / config.dx_ft;  // rad/ft
  for (Component c : config.components) {
    const ComponentSpectrum s = ComponentSpectrum::make(c, tp);
    const double above = 1.0 - s.cumulative(omega_nyquist) / s.variance();
    if (above > 0.05)
      out.push_back("run.dx_ft = " + format_number(config.dx_ft) + " ft: " +
                    format_number(std::round(1000 * above) / 10) + " % of the " +
                    std::string(component_name(c)) + " variance lies above the Nyquist frequency " +
                    format_number(omega_nyquist) + " rad/ft (refine Dx)");
  }
  return out;
}

}  // namespace gustmc
