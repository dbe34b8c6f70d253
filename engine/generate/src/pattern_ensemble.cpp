#include "gustmc/pattern_ensemble.hpp"

#include <stdexcept>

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

EnsembleDescription PatternEnsemble::description() const {
  EnsembleDescription d;
  d.method = Method::test_pattern;
  d.turbulence = turbulence_;
  d.grid = {dx_ft_, samples_};
  for (Component c : components_) d.components.push_back({c, std::nullopt, std::nullopt});
  return d;
}

}  // namespace gustmc
