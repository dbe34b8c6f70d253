#include "gustmc/dryden_ensemble.hpp"

#include "dryden_channel_args.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "gustmc/error.hpp"
#include "gustmc/kernels/dryden_cpu.hpp"
#include "gustmc/kernels/lane_width.hpp"

namespace gustmc {

struct DrydenEnsemble::KernelCoefficients {
  std::vector<kernels::DrydenChannelCoeffs> channel;
};

DrydenEnsemble::DrydenEnsemble(const DrydenEnsembleConfig& cfg) {
  model_.turbulence = cfg.turbulence;
  model_.components = cfg.components;
  model_.filter = cfg.filter;
  model_.rate_method = cfg.rate_method;
  model_.signs = cfg.signs;
  model_.tail = cfg.tail;
  cfg.grid.validate("generator");
  require(cfg.grid.samples <= (std::int64_t{1} << 40), "generator.samples",
          static_cast<double>(cfg.grid.samples), "[1, 2^40]");
  dx_ft_ = cfg.grid.dx_ft;
  n_samples_ = cfg.grid.samples;
  arch_ = cfg.arch ? *cfg.arch : kernels::default_cpu_arch();
  if (!kernels::cpu_arch_available(arch_))
    throw Error(Errc::backend, "generator.arch",
                std::string(kernels::cpu_arch_name(arch_)) + " is not available on this CPU/build");
  lanes_ = kernels::float_lanes(arch_);
  channels_ = plan_dryden_channels(model_, dx_ft_, kernels::dryden_max_lag);

  auto coeffs = std::make_shared<KernelCoefficients>();
  for (const DrydenChannelPlan& ch : channels_) coeffs->channel.push_back(dryden_channel_coefficients(ch));
  coeffs_ = std::move(coeffs);
}

kernels::DrydenChannelArgs dryden_channel_args(const DrydenChannelPlan& ch,
                                               const kernels::DrydenChannelCoeffs& coeffs,
                                               std::int64_t n_samples, std::int64_t ld,
                                               std::uint64_t seed, std::uint64_t first,
                                               std::int64_t column_begin, std::int64_t column_end) {
  kernels::DrydenChannelArgs a;
  a.coeffs = &coeffs;
  a.rate_by_difference = ch.rate_by_difference;
  a.main_delayed = ch.main_delayed;
  a.lag = ch.delay.samples;
  a.rate_scale = static_cast<float>(ch.rate_scale);
  a.pre_roll = ch.pre_roll;
  a.n_samples = n_samples;
  a.ld = ld;
  a.seed = seed;
  a.first_realization = first;
  a.column_begin = column_begin;
  a.column_end = column_end;
  return a;
}

kernels::DrydenChannelCoeffs dryden_channel_coefficients(const DrydenChannelPlan& ch) {
  kernels::DrydenChannelCoeffs k;
  const DiscreteSystem& s = ch.system;
  k.states = s.states();
  k.noises = s.noises();
  if (!(k.states <= kernels::dryden_max_states && (k.noises == 1 || k.noises == k.states)) ||
      (ch.rate_by_difference && k.noises != 1))  // the kernel's difference path has M = 1
    throw Error(Errc::invalid_input, "generator.filter", "internal: unsupported filter order");
  for (int i = 0; i < k.states; ++i) {
    for (int j = 0; j < k.states; ++j) k.phi[i][j] = static_cast<float>(s.Phi(i, j));
    for (int j = 0; j < k.noises; ++j) k.gamma[i][j] = static_cast<float>(s.Gamma(i, j));
    for (int j = 0; j <= i; ++j) k.init[i][j] = static_cast<float>(ch.init(i, j));
    for (int r = 0; r < std::min(2, s.C.rows); ++r) k.out[r][i] = static_cast<float>(s.C(r, i));
  }
  k.component = ch.stream_component;
  return k;
}

Method DrydenEnsemble::method() const { return filter_method(model_.filter); }

EnsembleDescription DrydenEnsemble::description() const {
  EnsembleDescription d;
  d.method = method();
  d.turbulence = model_.turbulence;
  d.grid = {dx_ft_, n_samples_};
  for (Component c : model_.components) {
    ComponentDescription cd{c, std::nullopt, std::nullopt};
    for (const DrydenChannelPlan& ch : channels_) {
      if (ch.main != c && !(ch.has_rate && ch.rate == c)) continue;
      FormingFilterFacts f;
      f.discrete = ch.system;
      f.continuous = ch.continuous;
      const bool rate = ch.main != c;
      f.by_difference = rate && ch.rate_by_difference;
      f.row = rate && !ch.rate_by_difference ? 1 : 0;
      f.delay_samples = f.by_difference ? ch.delay.samples : 0;
      f.rate_scale = f.by_difference ? ch.rate_scale : 0.0;
      cd.filter = std::move(f);
    }
    d.components.push_back(std::move(cd));
  }
  return d;
}
std::string DrydenEnsemble::backend() const {
  std::string b = "cpu-";
  return b.append(kernels::cpu_arch_name(arch_));
}

std::int64_t DrydenEnsemble::checked_columns(std::int64_t count, const BatchView<float>& out,
                                             std::int64_t rows) const {
  require(count >= 0, "generate.count", static_cast<double>(count), "[0, inf)");
  const std::int64_t padded = (count + lanes_ - 1) / lanes_ * lanes_;
  require(out.ld >= padded && out.ld % lanes_ == 0, "generate.ld", static_cast<double>(out.ld),
          std::string(">= count rounded up to ").append(std::to_string(lanes_)).append(" and a multiple of it"));
  require(out.n_samples >= rows, "generate.n_samples", static_cast<double>(out.n_samples),
          std::string(">= ").append(std::to_string(rows)));
  return padded;
}

std::vector<char> DrydenEnsemble::channels_to_run(const BatchView<float>& out) const {
  // A channel is run when it has a buffer for all of its outputs, skipped when it has none.
  std::vector<char> run(channels_.size());
  bool any = false;
  for (std::size_t c = 0; c < channels_.size(); ++c) {
    const DrydenChannelPlan& ch = channels_[c];
    const bool main = ch.store_main && out[ch.main], rate = ch.has_rate && out[ch.rate];
    if ((ch.store_main && !main && rate) || (ch.has_rate && !rate && main))
      throw Error(Errc::invalid_input, "generate.out",
                  std::string("no buffer for ")
                      .append(component_name(main ? ch.rate : ch.main))
                      .append(", made in one pass with ")
                      .append(component_name(main ? ch.main : ch.rate)));
    run[c] = main || rate;
    any |= run[c];
  }
  if (!any)
    throw Error(Errc::invalid_input, "generate.out",
                "no buffer for any requested component (" + std::to_string(model_.components.size()) +
                    " requested)");
  return run;
}

void DrydenEnsemble::generate(std::uint64_t seed, std::uint64_t first, std::int64_t count,
                              const BatchView<float>& out) const {
  const std::int64_t padded = checked_columns(count, out, n_samples_);
  const std::vector<char> run = channels_to_run(out);
  // Blocks of 4 vectors (the kernel's groups in flight) are the unit of work per thread.
  const std::int64_t block = 4 * static_cast<std::int64_t>(lanes_);
  const std::int64_t blocks = (padded + block - 1) / block;
#pragma omp parallel for schedule(dynamic, 1)
  for (std::int64_t b = 0; b < blocks; ++b) {
    for (std::size_t c = 0; c < channels_.size(); ++c) {
      if (!run[c]) continue;
      const DrydenChannelPlan& ch = channels_[c];
      kernels::DrydenChannelArgs a = dryden_channel_args(ch, coeffs_->channel[c], n_samples_, out.ld, seed,
                                                         first, b * block,
                                                         std::min(padded, (b + 1) * block));
      a.out_main = ch.store_main ? out[ch.main] : nullptr;
      a.out_rate = ch.has_rate ? out[ch.rate] : nullptr;
      kernels::dryden_channel_cpu(arch_, a);
    }
  }
}

void DrydenEnsemble::generate_pieces(std::uint64_t seed, std::uint64_t first, std::int64_t count,
                                     const BatchView<float>& out, std::int64_t piece,
                                     const PieceDone& done) const {
  require(piece > 0 && piece % 256 == 0, "piece", static_cast<double>(piece),
          "positive multiples of 256 samples");
  const std::int64_t padded = checked_columns(count, out, std::min(piece, n_samples_));
  const std::vector<char> run = channels_to_run(out);
  if (count == 0) return;
  std::vector<float> state;
  for (std::size_t c = 0; c < channels_.size(); ++c) {
    if (!run[c]) continue;
    const DrydenChannelPlan& ch = channels_[c];
    std::vector<Component> group;
    if (ch.store_main) group.push_back(ch.main);
    if (ch.has_rate) group.push_back(ch.rate);
    const std::int64_t lag = ch.rate_by_difference ? ch.delay.samples : 0;
    state.assign(std::size_t(padded / lanes_ * (coeffs_->channel[c].states + lag) * lanes_), 0.0f);
    for (std::int64_t n0 = 0; n0 < n_samples_; n0 += piece) {
      const std::int64_t n = std::min(piece, n_samples_ - n0);
      kernels::DrydenChannelArgs a =
          dryden_channel_args(ch, coeffs_->channel[c], n, out.ld, seed, first, 0, padded);
      a.sample_begin = n0;
      a.state = state.data();
      a.out_main = ch.store_main ? out[ch.main] : nullptr;
      a.out_rate = ch.has_rate ? out[ch.rate] : nullptr;
      kernels::dryden_channel_cpu(arch_, a);
      done(group, n0, n);
    }
  }
}

std::vector<std::vector<Component>> DrydenEnsemble::component_groups() const {
  std::vector<std::vector<Component>> g;
  for (const DrydenChannelPlan& ch : channels_) {
    std::vector<Component> group;
    if (ch.store_main) group.push_back(ch.main);
    if (ch.has_rate) group.push_back(ch.rate);
    if (!group.empty()) g.push_back(std::move(group));
  }
  return g;
}

std::vector<Attribute> DrydenEnsemble::attributes() const {
  const TurbulenceParameters& t = model_.turbulence;
  std::vector<Attribute> a = {
      {"method", std::string(method_name(method()))},
      {"filter", std::string(dryden_filter_name(model_.filter))},
      {"rate_method", std::string(rate_method_name(model_.rate_method))},
      {"rate_signs", std::string(rate_signs_name(model_.signs))},
      {"dx_ft", dx_ft_},
      {"n_samples", n_samples_},
      {"backend", backend()},
      {"model", std::string(model_name(t.model))},
      {"spec", std::string(spec_name(t.spec))},
      {"sigma_u_fps", t.sigma_u_fps}, {"sigma_v_fps", t.sigma_v_fps}, {"sigma_w_fps", t.sigma_w_fps},
      {"L_u_ft", t.L_u_ft}, {"L_v_ft", t.L_v_ft}, {"L_w_ft", t.L_w_ft},
      {"wingspan_ft", t.wingspan_ft}, {"airspeed_fps", t.airspeed_fps},
      {"tail.vertical_arm_ft", model_.tail.vertical_arm_ft},
      {"tail.horizontal_arm_ft", model_.tail.horizontal_arm_ft},
      {"tail.canard", static_cast<std::int64_t>(model_.tail.canard)},
      {"noise", std::string("Philox4x32-10 keyed (seed, white_noise=3, component, realization); "
                            "normal j of a channel = call j/4, Box-Muller words (0,1)->j%4=0,1, "
                            "(2,3)->2,3, u1=(w+1/2)2^-32, angle=2pi((w+1/2)2^-32-1/2); "
                            "stationary start x0 = init z, z from initial_state=4")},
      {"recursion", std::string("x_{s+1} = phi x_s + gamma e_s (e_s: noises normals of step s), "
                                "y_s = out[0] x_s, rate_s = out[1] x_s or (y_s - y_{s-lag}) * "
                                "rate_scale; sample n = step n + pre_roll")},
  };
  for (std::size_t c = 0; c < channels_.size(); ++c) {
    const DrydenChannelPlan& ch = channels_[c];
    const std::string p = std::string("channel.").append(component_name(ch.main)).append(".");
    const DiscreteSystem& s = ch.system;
    a.push_back({p + "states", static_cast<std::int64_t>(s.states())});
    a.push_back({p + "noises", static_cast<std::int64_t>(s.noises())});
    a.push_back({p + "phi", s.Phi.a});
    a.push_back({p + "gamma", s.Gamma.a});
    a.push_back({p + "out", s.C.a});
    a.push_back({p + "init", ch.init.a});
    a.push_back({p + "stream_component", static_cast<std::int64_t>(ch.stream_component)});
    if (ch.has_rate) a.push_back({p + "rate", std::string(component_name(ch.rate))});
    if (ch.rate_by_difference) {
      a.push_back({p + "lag_samples", static_cast<std::int64_t>(ch.delay.samples)});
      a.push_back({p + "difference_base_ft", ch.delay.distance_ft});
      a.push_back({p + "rate_scale_per_ft", ch.rate_scale});
      a.push_back({p + "pre_roll", static_cast<std::int64_t>(ch.pre_roll)});
      a.push_back({p + "main_delayed", static_cast<std::int64_t>(ch.main_delayed)});
    }
  }
  return a;
}

}  // namespace gustmc
