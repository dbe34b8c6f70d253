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
#include "gustmc/ensemble_description.hpp"
#include "gustmc/generator.hpp"
#include "gustmc/linear_response.hpp"
#include "gustmc/name_table.hpp"

namespace gustmc {

/// CS-25.341(b)(3): the reference turbulence intensity U_sigma,ref [ft/s TAS] at V_C, decreasing
/// linearly from 90 ft/s at sea level to 79 ft/s at 24,000 ft, then constant at 79 ft/s to
/// 60,000 ft, where the text ends (held constant above). U_sigma = U_sigma,ref F_g; this is F_g = 1.
double cs25_u_sigma_fps(double altitude_ft);

/// loads.model: which linear model responds to the gusts.
enum class LoadsModelKind {
  none,
  example_747,        ///< rigid Boeing 747 in plunge and pitch (NASA CR-2144 condition 5)
  state_space,        ///< the user's A, B, C, D
  transfer_function,  ///< the user's numerator / denominator, one input and one output
};
inline constexpr NameTable<LoadsModelKind, 4> loads_model_names{
    {{LoadsModelKind::none, "none"},
     {LoadsModelKind::example_747, "example-747"},
     {LoadsModelKind::state_space, "state-space"},
     {LoadsModelKind::transfer_function, "transfer-function"}}};

/// The linear aircraft response run over every realization (the loads.* keys of `gustmc run`).
struct LoadsSettings {
  LoadsModelKind model = LoadsModelKind::none;
  std::int64_t states = 0;            ///< state-space: n
  std::vector<double> A, B, C, D;     ///< state-space, row-major, time in s
  std::vector<double> numerator, denominator;  ///< transfer-function, highest power first
  std::vector<Component> inputs{Component::w};  ///< gust components driving the model
  std::vector<std::string> outputs;            ///< output names (state-space / TF)
  std::vector<std::string> output_units;
  double u_sigma_fps = 0;             ///< CS-25.341(b)(3) U_sigma; 0 = from altitude
  double design_rate_per_hour = 2e-5; ///< the exceedance rate of the design load
  double skip_s = -1;                 ///< transient left out of the statistics; < 0 = 5 / min|Re lambda|
  bool store_histories = true;        ///< write the output histories beside the gusts
};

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

/// The model of `settings` driven by the gusts of `gusts` (their airspeed, altitude and sampling;
/// dt = Dx / V). nullopt when loads.model = none, or when the default model's transient does not
/// fit the record. Throws Error naming the loads.* key at fault (dimensions, non-finite entries,
/// an unstable A, an input not among the gust components).
std::optional<LoadsModel> make_loads_model(const LoadsSettings& settings,
                                           const EnsembleDescription& gusts);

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
