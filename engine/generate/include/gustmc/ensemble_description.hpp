// What an EnsembleGenerator makes, as typed facts: the method, the spec point its spectra come
// from, the sampling and, per component, what the method builds (a sum of sinusoids: its terms,
// amplitude and line frequencies; a forming filter: the discrete system it runs and the continuous
// filter behind it). The analysis compares the data with the process these describe.
#pragma once
#include <cstdint>
#include <optional>
#include <vector>

#include "gustmc/component.hpp"
#include "gustmc/method.hpp"
#include "gustmc/mil_spec.hpp"
#include "gustmc/sample_grid.hpp"
#include "gustmc/state_space.hpp"

namespace gustmc {

/// The K-term sum of sinusoids of one component (Beal Eqs. 7-14).
struct SumOfSinusoidsFacts {
  int terms = 0;                       ///< K
  double amplitude = 0;                ///< A of every term
  double generated_variance = 0;       ///< K A^2 / 2: what the terms carry
  std::vector<double> omega_centroid;  ///< the term frequencies Omega_k [rad/ft] (segment centroids)
  double band_edge_rad_per_ft = 0;     ///< the top segment's upper edge (may be infinite)
  bool fixed_frequencies = true;       ///< the centroids themselves (a line spectrum), else drawn per realization
};

/// One component of a forming-filter method: output `row` of `discrete` driven by unit white noise
/// (what the generator runs, exactly discretized or Beal's recursions), and the continuous filter
/// it realizes (exact, vk-rational) or approximates (Beal's recursions approximate the spec's). A
/// rate by differences along the fuselage (Beal Eqs. 45-46) is rate_scale (y_s - y_{s-n}) of the
/// channel's main output y (row 0), n = delay_samples.
struct FormingFilterFacts {
  DiscreteSystem discrete;
  ContinuousSystem continuous;
  int row = 0;
  bool by_difference = false;
  long delay_samples = 0;
  double rate_scale = 0;  ///< sign / (n Dx) [1/ft]
};

struct ComponentDescription {
  Component component = Component::u;
  std::optional<SumOfSinusoidsFacts> sos;      ///< the sum-of-sinusoids methods only
  std::optional<FormingFilterFacts> filter;    ///< the forming-filter methods only
};

struct EnsembleDescription {
  Method method = Method::test_pattern;
  TurbulenceParameters turbulence{};  ///< the MIL-F-8785C / MIL-HDBK-1797 point of the spectra
  SampleGrid grid;
  std::vector<ComponentDescription> components;  ///< in the generator's components() order

  std::vector<Component> component_list() const;
};

}  // namespace gustmc
