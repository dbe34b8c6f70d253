// The linear aircraft response of a run (the [loads] keys): a continuous state space built from
// the configuration (the built-in example airplane, a user state space, or a transfer function),
// discretized exactly at the run's time step dt = Dx / V, and run over every realization of a block
// in the SoA layout, vectorized across realizations like the generators.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gustmc/component.hpp"
#include "gustmc/generator.hpp"
#include "gustmc/linear_response.hpp"
#include "gustmc/run_config.hpp"

namespace gustmc {

/// CS-25.341(b)(3): the limit turbulence intensity U_sigma [ft/s TAS] at V_C: 85 ft/s from sea
/// level to 24,000 ft, then decreasing linearly to 30 ft/s at 60,000 ft (constant above).
double cs25_u_sigma_fps(double altitude_ft);

struct LoadsModel {
  ContinuousStateSpace system;     ///< time in s; inputs = gust components, outputs = loads
  DiscreteStateSpace discrete;     ///< first-order hold at dt_s
  std::vector<Component> inputs;   ///< the gust component of each input column
  double airspeed_fps = 0, dt_s = 0;
  std::int64_t skip_samples = 0;   ///< start-up transient (the response starts from rest)
  double u_sigma_fps = 0;          ///< CS-25.341(b)(3) design intensity
  double design_rate_per_hour = 2e-5;
  bool store_histories = true;
  std::string description;         ///< what the model is and where its numbers come from
  std::vector<Attribute> attributes() const;  ///< provenance for /analysis/loads
};

/// nullopt when loads.model = none. Throws Error naming the loads.* key at fault (dimensions,
/// non-finite entries, an unstable A, an input not among run.components).
std::optional<LoadsModel> make_loads_model(const RunConfig& config);

/// Response histories of one block: `gusts` as generated ([sample][ld], realizations fastest),
/// `out[i]` output i in the same layout (ld of `gusts`). Every realization starts from rest;
/// OpenMP across groups of realizations, each realization's arithmetic independent of the split.
/// With ld a multiple of 16 the lanes up to count rounded up to 16 are computed and written too
/// (a block's padding), in SIMD groups of 16.
void run_loads_response(const LoadsModel& model, const BatchView<float>& gusts, std::int64_t count,
                        float* const* out);
/// The same for realizations [r0, r1) only, on the calling thread.
void run_loads_response_range(const LoadsModel& model, const BatchView<float>& gusts,
                              std::int64_t r0, std::int64_t r1, float* const* out);
/// The response in pieces: samples [n0, n0 + gusts.n_samples) of realizations [r0, r1) (rows of
/// `gusts` and `out` relative to n0). `x` holds the state (n_states x gusts.ld doubles): zero (at
/// rest) for the piece at n0 = 0, as the previous piece left it for a later one, `prev` then
/// holding each input's sample n0 - 1 (row 0, same ld). The bits of run_loads_response_range over
/// the whole record.
void run_loads_response_piece(const LoadsModel& model, const BatchView<float>& gusts,
                              const BatchView<float>* prev, std::int64_t r0, std::int64_t r1,
                              float* const* out, double* x);

}  // namespace gustmc
