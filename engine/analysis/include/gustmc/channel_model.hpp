// What each channel of an analysis is compared with: the process its generator realizes (its own
// spectrum, line set or filters, the sampled sequence's autocorrelation and lag-1 correlation) and
// the spec spectrum beside it; for loads outputs the response of the linear model to that process.
#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "gustmc/ensemble_description.hpp"
#include "gustmc/loads_model.hpp"

namespace gustmc {

/// What one channel is compared with. Spatial throughout (Omega rad/ft, xi ft); rates per second
/// follow with V.
struct ChannelModel {
  std::string name, unit;
  bool is_load = false;
  double sigma_spec = 0;       ///< sqrt of the spec spectrum's variance (whole band)
  double sigma_expected = 0;   ///< what the generator is built to produce (SoS: retained power)
  std::function<double(double)> psd;              ///< one-sided target Phi(Omega)
  std::function<double(double)> autocorrelation;  ///< R(xi); empty when there is no closed form
  double band_rad_per_ft = 0;  ///< Rice's band: the SoS band edge, else the Nyquist pi/Dx
  double m0_band = 0, m2_band = 0;  ///< int_0^band Omega^k Phi, k = 0, 2
  double rho1 = 0;             ///< correlation of neighbouring samples of the generated process
  int sos_terms = 0;           ///< K (0: not a sum of sinusoids)
  double sos_amplitude = 0;    ///< A of each term
  std::vector<double> sos_omega;  ///< the term frequencies (segment centroids) [rad/ft]
  std::int64_t skip_samples = 0;
  /// Where the process the generator makes departs from the spec's sampled process (sigma, the
  /// sampled spectrum, the lag-1 correlation), by how much and from which frequency; empty where
  /// it does not (a forming-filter method within 1 % in sigma and 10 % in the spectrum).
  std::string spec_departure;
  double n0_rice_per_ft() const;  ///< (1/2 pi) sqrt(m2_band / m0_band)
};

/// The channel models of an ensemble: one per gust component of `ensemble`, then one per output of
/// `loads`.
std::vector<ChannelModel> channel_models(const EnsembleDescription& ensemble,
                                         const std::optional<LoadsModel>& loads);

}  // namespace gustmc
