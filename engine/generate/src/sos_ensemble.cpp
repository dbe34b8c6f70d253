#include "gustmc/sos_ensemble.hpp"

#include <cmath>
#include <string>

#include "gustmc/error.hpp"
#include "gustmc/spectrum.hpp"

namespace gustmc {

SosEnsemble::SosEnsemble(const SosEnsembleConfig& config) : config_(config) {
  if (config_.components.empty())
    throw Error(Errc::invalid_input, "generator.components", "an empty list is outside {u ... r}");
  SosPlanOptions opt;
  opt.kernel = config_.kernel;
  opt.precision = config_.precision;
  opt.grid = config_.grid;
  opt.tolerance_rad = config_.tolerance_rad;
  opt.anchor_interval = config_.anchor_interval;
  opt.frequency_mode = config_.frequency_mode;
  opt.arch = config_.arch;
  for (Component c : config_.components) {
    for (const auto& p : plans_)
      if (p.component() == c)
        throw Error(Errc::invalid_input, "generator.components",
                    std::string(component_name(c)) + " listed twice is outside a set of components");
    const ComponentSpectrum spectrum = ComponentSpectrum::make(c, config_.turbulence);
    const Segmentation seg = equal_power_segmentation(spectrum, config_.segmentation);
    plans_.emplace_back(spectrum, seg, opt);
  }
}

std::vector<Component> SosEnsemble::components() const {
  std::vector<Component> out;
  for (const auto& p : plans_) out.push_back(p.component());
  return out;
}

std::vector<std::vector<Component>> SosEnsemble::component_groups() const {
  std::vector<std::vector<Component>> g;
  for (const auto& p : plans_) g.push_back({p.component()});
  return g;
}

bool SosEnsemble::generates_pieces() const {
  for (const auto& p : plans_)
    if (!p.generates_pieces()) return false;
  return true;
}

void SosEnsemble::generate_pieces(std::uint64_t seed, std::uint64_t first_realization,
                                  std::int64_t count, const BatchView<float>& out, std::int64_t piece,
                                  const PieceDone& done) const {
  if (out.n_samples < std::min(piece, config_.grid.samples))
    throw Error(Errc::invalid_input, "n_samples",
                std::to_string(out.n_samples) + " rows cannot hold a piece of " + std::to_string(piece));
  for (const auto& p : plans_) {
    float* dst = out[p.component()];
    if (!dst) continue;
    const std::vector<Component> group = {p.component()};
    p.execute_pieces(seed, first_realization, count, dst, out.ld, piece,
                     [&](std::int64_t n0, std::int64_t n) { done(group, n0, n); });
  }
}

int SosEnsemble::lane_multiple() const { return plans_.front().lane_multiple(); }
Method SosEnsemble::method() const { return sos_method(plans_.front().kernel()); }

EnsembleDescription SosEnsemble::description() const {
  EnsembleDescription d;
  d.method = method();
  d.turbulence = config_.turbulence;
  d.grid = config_.grid;
  for (const SosPlan& p : plans_) {
    const Segmentation& s = p.segmentation();
    SumOfSinusoidsFacts f;
    f.terms = s.terms();
    f.amplitude = s.amplitude;
    f.generated_variance = s.generated_variance();
    for (const Segment& seg : s.segments) f.omega_centroid.push_back(seg.omega_centroid);
    f.band_edge_rad_per_ft = s.segments.empty() ? HUGE_VAL : s.segments.back().omega_hi;
    f.fixed_frequencies = config_.frequency_mode == FrequencyMode::fixed;
    d.components.push_back({p.component(), std::move(f), std::nullopt});
  }
  return d;
}
std::string SosEnsemble::backend() const { return plans_.front().backend(); }

const SosPlan& SosEnsemble::plan(Component c) const {
  for (const auto& p : plans_)
    if (p.component() == c) return p;
  throw Error(Errc::invalid_input, "component",
              std::string(component_name(c)) + " is outside the generated components");
}

void SosEnsemble::generate(std::uint64_t seed, std::uint64_t first_realization, std::int64_t count,
                           const BatchView<float>& out) const {
  if (out.n_samples != config_.grid.samples)
    throw Error(Errc::invalid_input, "n_samples",
                std::to_string(out.n_samples) + " is outside {" +
                    std::to_string(config_.grid.samples) + "} (the plan's record length)");
  for (const auto& p : plans_) {
    float* dst = out[p.component()];
    if (dst != nullptr) p.execute(seed, first_realization, count, dst, out.ld);
  }
}

std::vector<Attribute> SosEnsemble::attributes() const {
  const SosPlan& p0 = plans_.front();
  std::vector<Attribute> a;
  a.push_back({"generator.method", std::string(method_name(method()))});
  a.push_back({"generator.kernel", std::string(sos_kernel_name(p0.kernel()))});
  a.push_back({"generator.precision", std::string(sos_precision_name(p0.precision()))});
  a.push_back({"generator.arch", p0.backend()});
  a.push_back({"generator.frequency_mode", std::string(frequency_mode_name(config_.frequency_mode))});
  a.push_back({"generator.fraction", config_.segmentation.fraction});
  a.push_back({"generator.tail_policy", std::string(tail_policy_name(config_.segmentation.tail))});
  a.push_back({"generator.rescale_to_full_variance",
               static_cast<std::int64_t>(config_.segmentation.rescale_to_full_variance)});
  a.push_back({"generator.tolerance_rad", config_.tolerance_rad});
  a.push_back({"generator.anchor_interval", static_cast<std::int64_t>(p0.anchor_interval())});
  a.push_back({"generator.term_error_bound", p0.term_error_bound()});
  a.push_back({"generator.dx_ft", config_.grid.dx_ft});
  a.push_back({"generator.samples", config_.grid.samples});
  a.push_back({"generator.phase_stream", std::string("philox4x32-10 (seed, sos_phase=1, component, "
                                                     "realization), call k, word 0")});
  for (const auto& p : plans_) {
    const std::string c(component_name(p.component()));
    const Segmentation& s = p.segmentation();
    std::vector<double> lo, hi, ce;
    for (const auto& seg : s.segments) {
      lo.push_back(seg.omega_lo);
      hi.push_back(seg.omega_hi);
      ce.push_back(seg.omega_centroid);
    }
    a.push_back({c + ".terms", static_cast<std::int64_t>(s.terms())});
    a.push_back({c + ".amplitude", s.amplitude});
    a.push_back({c + ".total_power", s.total_power});
    a.push_back({c + ".retained_power", s.retained_power});
    a.push_back({c + ".generated_variance", s.generated_variance()});
    a.push_back({c + ".omega_lo", lo});
    a.push_back({c + ".omega_hi", hi});
    a.push_back({c + ".omega_centroid", ce});
  }
  return a;
}

}  // namespace gustmc
