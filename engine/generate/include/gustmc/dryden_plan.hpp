// The Dryden generator's plan: the kernel channels built from the turbulence parameters, the filter
// choice and the step dx (Beal 1993, Dryden section and "Angular Velocity Disturbance"), and the
// sample-by-sample stepper for a flight-simulation loop (airspeed may change every step).
//
// A channel is one noise stream through one discrete system: u; v (+ r); w (+ q); p. q and r come
// from the w and v channels, by differences along the fuselage (ring buffer, Eqs. 45-46) or by the
// spec's filters appended to the w / v filter. With differences the process starts `pre_roll` =
// n (or m) samples before sample 0, so v / w of a realization differ with and without r / q by
// differences (the same configuration always gives the same bits).
#pragma once
#include <cstdint>
#include <deque>
#include <vector>

#include "gustmc/angular_rates.hpp"
#include "gustmc/component.hpp"
#include "gustmc/forming_filter.hpp"
#include "gustmc/mil_spec.hpp"
#include "gustmc/state_space.hpp"

namespace gustmc {

/// The physics choices shared by the ensemble generator and the stepper.
struct DrydenModel {
  TurbulenceParameters turbulence{};
  std::vector<Component> components{Component::u, Component::v, Component::w};
  DrydenFilter filter = DrydenFilter::exact;
  RateMethod rate_method = RateMethod::differences;
  RateSigns signs = RateSigns::plus_q_minus_r;
  TailArms tail{};
};

struct DrydenChannelPlan {
  Component main = Component::u;  ///< u, v, w or p
  bool store_main = false;        ///< main requested (else computed for its rate only)
  bool has_rate = false;          ///< q on the w channel, r on the v channel
  Component rate = Component::q;
  DiscreteSystem system;          ///< output row 0 main, row 1 rate (filter method)
  ContinuousSystem continuous;    ///< the filter `system` discretizes (Beal: the spec's it approximates)
  Matrix init;                    ///< Cholesky factor of the stationary covariance
  bool rate_by_difference = false;
  TailDelay delay{};              ///< n or m, d = n dx
  double rate_scale = 0;          ///< sign / d [1/ft]
  bool main_delayed = false;      ///< canard: w output is w_{i-m}
  int pre_roll = 0;
  std::uint32_t stream_component = 0;  ///< noise stream: the main component's index
};

/// Validates `model` and builds the channels for step dx_ft (> 0). `max_lag` bounds the tail delay.
/// Throws Error(invalid_input) naming the field: components empty or repeated, filter / model
/// mismatch (beal and exact are Dryden, vk-rational is von Karman), tail arms missing or outside
/// [dx/2, (max_lag + 1/2) dx), wingspan <= 0 when p, q or r are requested.
std::vector<DrydenChannelPlan> plan_dryden_channels(const DrydenModel& model, double dx_ft,
                                                    int max_lag);

/// Sample-by-sample generation for a simulation loop: a batch of `count` realizations advanced
/// together, in double precision with the reference normal transform. With a constant V dt it
/// reproduces DrydenEnsemble's realizations (same streams) up to fp32 rounding; when V dt changes,
/// the filters are rediscretized for the new dx (the state carries over: the same continuous
/// realization), and q, r by differences use the stored sample nearest the tail's position.
class DrydenStepper {
 public:
  DrydenStepper(DrydenModel model, std::uint64_t seed, std::uint64_t first_realization,
                std::int64_t count);
  /// Moves every realization dx = airspeed_fps * dt_s [ft] along the path and writes the new
  /// sample: component k (in components() order) of realization i at out[k * count + i]. The first
  /// call writes the initial sample (dx then only sets the filters and the tail delays).
  void step(double airspeed_fps, double dt_s, float* out);
  const std::vector<Component>& components() const noexcept { return model_.components; }
  std::int64_t count() const noexcept { return count_; }
  double position_ft() const noexcept { return position_ft_; }

 private:
  static constexpr int dryden_stepper_max_states = 4;
  void rebuild(double dx_ft);
  void advance(std::size_t channel);  // x_{s+1} = Phi x_s + Gamma e_s for every realization
  void record(std::size_t channel, double position_ft);  // main output into the delay history
  void emit(float* out) const;
  double arm_of(const DrydenChannelPlan& ch) const;

  DrydenModel model_;
  std::uint64_t seed_, first_;
  std::int64_t count_;
  double dx_ft_ = 0;
  double position_ft_ = 0;
  bool started_ = false;
  std::vector<DrydenChannelPlan> channels_;
  std::vector<std::int64_t> steps_;         ///< per channel: step index s of the state (noise index)
  std::vector<std::vector<double>> state_;  ///< [channel][realization * K + i]
  struct History {
    std::deque<double> position;
    std::deque<std::vector<double>> value;  ///< per sample: [realization]
  };
  std::vector<History> history_;  ///< per channel (used with differences)
};

}  // namespace gustmc
