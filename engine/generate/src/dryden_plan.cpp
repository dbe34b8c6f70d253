#include "gustmc/dryden_plan.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "gustmc/error.hpp"
#include "gustmc/kernels/normal_transform.hpp"
#include "gustmc/kernels/random_stream.hpp"

namespace gustmc {
namespace {
constexpr double pi = 3.14159265358979323846;

bool wants(const DrydenModel& m, Component c) {
  return std::find(m.components.begin(), m.components.end(), c) != m.components.end();
}

/// The forming filter of a velocity / roll channel (before any rate lag).
ContinuousSystem continuous_filter(const DrydenModel& m, Component c) {
  const TurbulenceParameters& t = m.turbulence;
  const bool vk = m.filter == DrydenFilter::vk_rational;
  switch (c) {
    case Component::u:
      return vk ? vk_longitudinal_filter(t.sigma_u_fps, t.L_u_8785c_ft())
                : dryden_longitudinal_filter(t.sigma_u_fps, t.L_u_8785c_ft());
    case Component::v:
      return vk ? vk_lateral_filter(t.sigma_v_fps, t.L_v_8785c_ft())
                : dryden_lateral_filter(t.sigma_v_fps, t.L_v_8785c_ft());
    case Component::w:
      return vk ? vk_lateral_filter(t.sigma_w_fps, t.L_w_8785c_ft())
                : dryden_lateral_filter(t.sigma_w_fps, t.L_w_8785c_ft());
    default:
      // Roll: the same first-order filter for every model (MIL-F-8785C gives one Phi_p).
      return roll_filter(t.sigma_w_fps, t.L_w_8785c_ft(), t.wingspan_ft);
  }
}

DiscreteSystem beal_filter(const DrydenModel& m, Component c, double dx) {
  const TurbulenceParameters& t = m.turbulence;
  switch (c) {
    case Component::u:
      return beal_longitudinal(t.sigma_u_fps, t.L_u_8785c_ft(), dx);
    case Component::v:
      return beal_lateral(t.sigma_v_fps, t.L_v_8785c_ft(), dx);
    case Component::w:
      return beal_lateral(t.sigma_w_fps, t.L_w_8785c_ft(), dx);
    default:
      return beal_roll(t.sigma_w_fps, t.L_w_8785c_ft(), t.wingspan_ft, dx);
  }
}

}  // namespace

std::vector<DrydenChannelPlan> plan_dryden_channels(const DrydenModel& m, double dx, int max_lag) {
  require(std::isfinite(dx) && dx > 0, "generator.dx_ft", dx, "(0, inf) ft");
  if (m.components.empty())
    throw Error(Errc::invalid_input, "generator.components", "empty (allowed: a subset of u v w p q r)");
  for (std::size_t i = 0; i < m.components.size(); ++i)
    for (std::size_t j = i + 1; j < m.components.size(); ++j)
      if (m.components[i] == m.components[j])
        throw Error(Errc::invalid_input, "generator.components",
                    std::string(component_name(m.components[i])) + " is listed twice");
  const bool vk_model = m.turbulence.model == Model::von_karman;
  if (m.filter == DrydenFilter::vk_rational && !vk_model)
    throw Error(Errc::invalid_input, "generator.filter",
                "vk-rational approximates the von Karman spectra (turbulence.model = von-karman)");
  if (m.filter != DrydenFilter::vk_rational && vk_model)
    throw Error(Errc::invalid_input, "generator.filter",
                std::string(dryden_filter_name(m.filter)) +
                    " generates the Dryden spectra (turbulence.model = dryden; use vk-rational for "
                    "von Karman)");
  const bool angular = wants(m, Component::p) || wants(m, Component::q) || wants(m, Component::r);
  if (angular)
    require(std::isfinite(m.turbulence.wingspan_ft) && m.turbulence.wingspan_ft > 0,
            "turbulence.wingspan_ft", m.turbulence.wingspan_ft, "(0, inf) ft");

  std::vector<DrydenChannelPlan> out;
  for (Component c : {Component::u, Component::v, Component::w, Component::p}) {
    const Component rate = c == Component::w ? Component::q : Component::r;
    const bool has_rate = (c == Component::w || c == Component::v) && wants(m, rate);
    if (!wants(m, c) && !has_rate) continue;
    DrydenChannelPlan ch;
    ch.main = c;
    ch.store_main = wants(m, c);
    ch.has_rate = has_rate;
    ch.rate = rate;
    ch.stream_component = static_cast<std::uint32_t>(c);
    const double sign = rate == Component::q ? q_sign(m.signs) : r_sign(m.signs);
    // MIL-F-8785C: H_q lag 4b/(pi V), H_r lag 3b/(pi V) in time, i.e. 4b/pi, 3b/pi ft in x.
    const double lag_ft = (rate == Component::q ? 4.0 : 3.0) * m.turbulence.wingspan_ft / pi;
    const bool by_filter = has_rate && m.rate_method == RateMethod::filter;
    ContinuousSystem cs = continuous_filter(m, c);
    if (by_filter) cs = with_rate_lag(cs, 0, lag_ft, sign);
    ch.continuous = cs;
    if (m.filter == DrydenFilter::beal) {
      ch.system = beal_filter(m, c, dx);
      if (by_filter) ch.system = with_tustin_rate_lag(ch.system, lag_ft, sign);
    } else {
      ch.system = discretize_exact(cs, dx);
      // One output: the innovations form has the same exact statistics with one normal per step
      // (the normal transform dominates the generator's cost, so one normal instead of several).
      if (!by_filter && ch.system.noises() > 1) ch.system = innovations_form(ch.system);
    }
    if (has_rate && m.rate_method == RateMethod::differences) {
      ch.rate_by_difference = true;
      const bool q = rate == Component::q;
      ch.delay = tail_delay(q ? m.tail.horizontal_arm_ft : m.tail.vertical_arm_ft, dx, max_lag,
                            q ? "generator.tail.horizontal_arm_ft" : "generator.tail.vertical_arm_ft");
      ch.rate_scale = sign / ch.delay.distance_ft;  // Eqs. 45-46: divide by d = n dx
      ch.main_delayed = q && m.tail.canard;
      ch.pre_roll = ch.delay.samples;
    }
    ch.init = cholesky_lower(stationary_covariance(ch.system));
    out.push_back(std::move(ch));
  }
  return out;
}

// ---- stepper ------------------------------------------------------------------------------------

DrydenStepper::DrydenStepper(DrydenModel model, std::uint64_t seed, std::uint64_t first,
                             std::int64_t count)
    : model_(std::move(model)), seed_(seed), first_(first), count_(count) {
  require(count >= 1, "stepper.count", static_cast<double>(count), "[1, inf)");
  // Validate now with a nominal step (tail delays are checked again at the first real step).
  const double nominal = model_.turbulence.airspeed_fps * 0.01;
  DrydenModel probe = model_;
  probe.rate_method = RateMethod::filter;  // the tail arms depend on dx: checked at step 1
  (void)plan_dryden_channels(probe, std::isfinite(nominal) && nominal > 0 ? nominal : 1.0, 1 << 30);
}

namespace {
/// Normal j of stream (seed, purpose, component, realization): call j/4, words (0,1) or (2,3),
/// cosine for even j, sine for odd j (the kernel's mapping, in double precision).
double stream_normal(std::uint64_t seed, kernels::StreamPurpose purpose, std::uint32_t comp,
                     std::uint64_t realization, std::uint64_t j) {
  const auto w = kernels::stream_words({seed, purpose, comp, realization}, j / 4);
  const int pair = static_cast<int>((j / 2) % 2);
  double z0, z1;
  kernels::normal_pair_reference(w[2 * pair], w[2 * pair + 1], z0, z1);
  return (j % 2) ? z1 : z0;
}
}  // namespace

void DrydenStepper::rebuild(double dx) {
  // Differences use the stored positions, so any delay of at least one sample is fine here.
  std::vector<DrydenChannelPlan> fresh = plan_dryden_channels(model_, dx, 1 << 30);
  if (!channels_.empty())
    for (std::size_t c = 0; c < fresh.size(); ++c) fresh[c].pre_roll = channels_[c].pre_roll;
  channels_ = std::move(fresh);
  dx_ft_ = dx;
}

void DrydenStepper::advance(std::size_t c) {
  const DiscreteSystem& sys = channels_[c].system;
  const int K = sys.states(), M = sys.noises();
  double e[dryden_stepper_max_states], xn[dryden_stepper_max_states];
  for (std::int64_t r = 0; r < count_; ++r) {
    double* x = &state_[c][static_cast<std::size_t>(r * K)];
    for (int k = 0; k < M; ++k)
      e[k] = stream_normal(seed_, kernels::StreamPurpose::white_noise, channels_[c].stream_component,
                           first_ + static_cast<std::uint64_t>(r),
                           static_cast<std::uint64_t>(steps_[c] * M + k));
    for (int i = 0; i < K; ++i) {
      double acc = 0;
      for (int k = 0; k < M; ++k) acc += sys.Gamma(i, k) * e[k];
      for (int j = 0; j < K; ++j) acc += sys.Phi(i, j) * x[j];
      xn[i] = acc;
    }
    std::copy(xn, xn + K, x);
  }
  ++steps_[c];
}

double DrydenStepper::arm_of(const DrydenChannelPlan& ch) const {
  return ch.rate == Component::q ? model_.tail.horizontal_arm_ft : model_.tail.vertical_arm_ft;
}

void DrydenStepper::record(std::size_t c, double position) {
  if (!channels_[c].rate_by_difference) return;
  const DiscreteSystem& sys = channels_[c].system;
  const int K = sys.states();
  std::vector<double> y(static_cast<std::size_t>(count_));
  for (std::int64_t r = 0; r < count_; ++r) {
    double acc = 0;
    for (int j = 0; j < K; ++j) acc += sys.C(0, j) * state_[c][static_cast<std::size_t>(r * K + j)];
    y[static_cast<std::size_t>(r)] = acc;
  }
  History& h = history_[c];
  h.position.push_back(position);
  h.value.push_back(std::move(y));
  // Keep the samples from the last one at or behind the tail's position onwards.
  const double tail = position - arm_of(channels_[c]);
  while (h.position.size() > 2 && h.position[1] <= tail) {
    h.position.pop_front();
    h.value.pop_front();
  }
}

void DrydenStepper::emit(float* out) const {
  for (std::size_t k = 0; k < model_.components.size(); ++k) {
    const Component want = model_.components[k];
    for (std::size_t c = 0; c < channels_.size(); ++c) {
      const DrydenChannelPlan& ch = channels_[c];
      const bool is_main = ch.main == want, is_rate = ch.has_rate && ch.rate == want;
      if (!is_main && !is_rate) continue;
      const DiscreteSystem& sys = ch.system;
      const int K = sys.states();
      // The stored sample nearest the tail's position (exactly i - n for a constant dx).
      std::size_t past = 0;
      double d = 0;
      if (ch.rate_by_difference) {
        const History& h = history_[c];
        double best = 1e300;
        for (std::size_t i = 0; i < h.position.size(); ++i) {
          const double dist = std::abs(h.position[i] - (position_ft_ - arm_of(ch)));
          if (dist < best) best = dist, past = i;
        }
        d = position_ft_ - h.position[past];
      }
      const double sign = ch.rate == Component::q ? q_sign(model_.signs) : r_sign(model_.signs);
      for (std::int64_t r = 0; r < count_; ++r) {
        const double* x = &state_[c][static_cast<std::size_t>(r * K)];
        double y = 0, y1 = 0;
        for (int j = 0; j < K; ++j) y += sys.C(0, j) * x[j];
        if (sys.C.rows > 1)
          for (int j = 0; j < K; ++j) y1 += sys.C(1, j) * x[j];
        double v;
        if (ch.rate_by_difference) {
          const double y_past = history_[c].value[past][static_cast<std::size_t>(r)];
          v = is_main ? (ch.main_delayed ? y_past : y) : (d > 0 ? sign * (y - y_past) / d : 0.0);
        } else {
          v = is_main ? y : y1;
        }
        out[k * static_cast<std::size_t>(count_) + static_cast<std::size_t>(r)] = static_cast<float>(v);
      }
    }
  }
}

void DrydenStepper::step(double airspeed_fps, double dt_s, float* out) {
  const double dx = airspeed_fps * dt_s;
  require(std::isfinite(dx) && dx > 0, "stepper.airspeed_fps*dt_s", dx, "(0, inf) ft");
  if (!started_) {
    // The batch kernel's tail bound does not apply here (the history is on the heap).
    rebuild(dx);
    const std::size_t n = channels_.size();
    state_.assign(n, {});
    history_.assign(n, {});
    steps_.assign(n, 0);
    for (std::size_t c = 0; c < n; ++c) {
      const int K = channels_[c].system.states();
      require(K <= dryden_stepper_max_states, "stepper.states", K, "[1, 4]");
      state_[c].assign(static_cast<std::size_t>(count_ * K), 0.0);
      for (std::int64_t r = 0; r < count_; ++r) {
        double z[dryden_stepper_max_states];
        for (int j = 0; j < K; ++j)
          z[j] = stream_normal(seed_, kernels::StreamPurpose::initial_state,
                               channels_[c].stream_component, first_ + static_cast<std::uint64_t>(r),
                               static_cast<std::uint64_t>(j));
        for (int i = 0; i < K; ++i) {
          double acc = 0;
          for (int j = 0; j <= i; ++j) acc += channels_[c].init(i, j) * z[j];
          state_[c][static_cast<std::size_t>(r * K + i)] = acc;
        }
      }
      // Pre-roll as in the batch kernel: this channel's process starts pre_roll samples before 0.
      const int pre = channels_[c].pre_roll;
      record(c, -pre * dx);
      for (int i = 1; i <= pre; ++i) {
        advance(c);
        record(c, (i - pre) * dx);
      }
    }
    position_ft_ = 0;
    started_ = true;
    emit(out);
    return;
  }
  if (dx != dx_ft_) rebuild(dx);
  position_ft_ += dx;
  for (std::size_t c = 0; c < channels_.size(); ++c) {
    advance(c);
    record(c, position_ft_);
  }
  emit(out);
}

}  // namespace gustmc
