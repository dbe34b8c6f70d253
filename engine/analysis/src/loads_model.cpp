#include "gustmc/loads_model.hpp"

#include <omp.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <vector>

#include "gustmc/error.hpp"
#include "gustmc/kernels/cpu_arch.hpp"
#include "gustmc/kernels/lti_group.hpp"
#include "gustmc/kernels/lti_kernel.hpp"
#include "gustmc/rigid_aircraft.hpp"

namespace gustmc {

double cs25_u_sigma_fps(double h) {
  if (h >= 24000.0) return 79.0;
  return 90.0 + (79.0 - 90.0) * std::max(h, 0.0) / 24000.0;
}

namespace {

/// The slowest decay rate min |Re(lambda)| of A [1/s]; throws unless every mode is stable.
double slowest_decay(const ContinuousStateSpace& s) {
  Eigen::MatrixXd A(s.n_states, s.n_states);
  for (int i = 0; i < s.n_states; ++i)
    for (int j = 0; j < s.n_states; ++j) A(i, j) = s.A[i * s.n_states + j];
  const Eigen::VectorXcd ev = A.eigenvalues();
  double slowest = INFINITY;
  for (int i = 0; i < ev.size(); ++i) {
    if (!(ev[i].real() < 0))
      throw Error(Errc::invalid_input, "loads.A",
                  "eigenvalue " + format_number(ev[i].real()) + (ev[i].imag() >= 0 ? "+" : "") +
                      format_number(ev[i].imag()) +
                      "i is not stable (Re < 0 needed for a stationary response)");
    slowest = std::min(slowest, -ev[i].real());
  }
  return slowest;
}

}  // namespace

std::optional<LoadsModel> make_loads_model(const LoadsSettings& s, const EnsembleDescription& gusts) {
  if (s.model == LoadsModelKind::none) return std::nullopt;
  const TurbulenceParameters& tp = gusts.turbulence;
  const std::int64_t samples = gusts.grid.samples;
  const std::vector<Component> components = gusts.component_list();
  std::vector<std::string> inputs;
  for (Component c : s.inputs) inputs.emplace_back(component_name(c));
  LoadsModel m;
  m.airspeed_fps = tp.airspeed_fps;
  m.dt_s = gusts.grid.dt_s(m.airspeed_fps);
  if (s.model == LoadsModelKind::example_747) {
    const RigidAircraft a = RigidAircraft::boeing_747_condition_5();
    const double rho = isa_density_slug_ft3(std::min(tp.altitude_ft, 36089.0));
    m.system = plunge_pitch_gust_model(a, m.airspeed_fps, rho);
    m.description = std::string(a.name) +
                    " (S = 5500 ft^2, c = 27.31 ft, W = 636,636 lbf, I_y = 33.1e6 slug ft^2), rigid "
                    "plunge and pitch with Kussner lift growth (Jones), ISA density at " +
                    format_number(std::min(tp.altitude_ft, 36089.0)) + " ft, V = " +
                    format_number(m.airspeed_fps) + " ft/s; outputs delta_nz [g], pitch_rate [rad/s]";
  } else if (s.model == LoadsModelKind::state_space) {
    ContinuousStateSpace& sys = m.system;
    sys.n_states = static_cast<int>(s.states);
    sys.n_inputs = static_cast<int>(inputs.size());
    sys.n_outputs = static_cast<int>(s.outputs.size());
    require(sys.n_states >= 1, "loads.states", double(s.states), "[1, 64] for loads.model = state-space");
    require(sys.n_outputs >= 1, "loads.outputs", 0, "at least one output name");
    auto sized = [&](const std::vector<double>& v, const char* key, int rows, int cols, bool zero_ok) {
      if (v.empty() && zero_ok) return std::vector<double>(std::size_t(rows * cols), 0.0);
      if (v.size() != std::size_t(rows * cols))
        throw Error(Errc::invalid_input, key,
                    std::to_string(v.size()) + " entries given, " + std::to_string(rows) + " x " +
                        std::to_string(cols) + " = " + std::to_string(rows * cols) +
                        " needed (row-major)");
      return v;
    };
    sys.A = sized(s.A, "loads.A", sys.n_states, sys.n_states, false);
    sys.B = sized(s.B, "loads.B", sys.n_states, sys.n_inputs, false);
    sys.C = sized(s.C, "loads.C", sys.n_outputs, sys.n_states, false);
    sys.D = sized(s.D, "loads.D", sys.n_outputs, sys.n_inputs, true);
    sys.input_names = inputs;
    sys.output_names = s.outputs;
    m.description = "user state space (" + std::to_string(sys.n_states) + " states)";
  } else {  // transfer-function
    if (inputs.size() != 1 || s.outputs.size() != 1)
      throw Error(Errc::invalid_input, "loads.outputs",
                  "a transfer function has one input (loads.inputs) and one output name");
    if (s.denominator.size() < 2)
      throw Error(Errc::invalid_input, "loads.denominator",
                  "at least degree 1 needed (coefficients highest power of s first)");
    if (s.numerator.empty() || s.numerator.size() > s.denominator.size())
      throw Error(Errc::invalid_input, "loads.numerator",
                  "1 ... len(loads.denominator) coefficients (a proper transfer function)");
    m.system = ContinuousStateSpace::from_transfer_function(
        s.numerator, s.denominator, inputs[0], s.outputs[0],
        s.output_units.empty() ? "" : s.output_units[0]);
    m.description = "user transfer function";
  }
  ContinuousStateSpace& sys = m.system;
  if (s.model != LoadsModelKind::example_747) {
    if (!s.output_units.empty() && s.output_units.size() != s.outputs.size())
      throw Error(Errc::invalid_input, "loads.output_units", "give one unit per output");
    sys.output_units = s.output_units;
    sys.output_units.resize(sys.output_names.size(), "");
  }
  sys.validate("loads");
  for (const std::string& name : sys.input_names) {
    const Component g = parse_component(name, "loads.inputs");
    if (std::find(components.begin(), components.end(), g) == components.end())
      throw Error(Errc::invalid_input, "loads.inputs",
                  "'" + name + "' drives the loads model but is not in run.components");
    m.inputs.push_back(g);
  }
  const double decay = slowest_decay(sys);
  m.discrete = discretize(sys, m.dt_s, InputHold::first_order);
  const double skip_s = s.skip_s >= 0 ? s.skip_s : 5.0 / decay;
  m.skip_samples = static_cast<std::int64_t>(std::ceil(skip_s / m.dt_s));
  if (m.skip_samples + 16 > samples)
    throw Error(Errc::invalid_input, "loads.skip_s",
                format_number(skip_s) + " s of transient (" + std::to_string(m.skip_samples) +
                    " samples) leaves fewer than 16 of the " + std::to_string(samples) +
                    " samples: lengthen run.length_ft, shorten loads.skip_s or set loads.model = none");
  m.u_sigma_fps = s.u_sigma_fps > 0 ? s.u_sigma_fps : cs25_u_sigma_fps(tp.altitude_ft);
  m.design_rate_per_hour = s.design_rate_per_hour;
  m.store_histories = s.store_histories;
  return m;
}

std::vector<Attribute> LoadsModel::attributes() const {
  std::string outs, units, ins;
  for (std::size_t i = 0; i < system.output_names.size(); ++i) {
    outs += (i ? "," : "") + system.output_names[i];
    units += (i ? "," : "") + system.output_units[i];
  }
  for (std::size_t i = 0; i < system.input_names.size(); ++i)
    ins += (i ? "," : "") + system.input_names[i];
  return {{"description", description},
          {"inputs", ins},
          {"outputs", outs},
          {"output_units", units},
          {"states", std::int64_t{system.n_states}},
          {"A", system.A},
          {"B", system.B},
          {"C", system.C},
          {"D", system.D},
          {"dt_s", dt_s},
          {"discretization", std::string("exact, first-order hold (Franklin, Powell & Workman "
                                         "sec. 6.3); response starts from rest")},
          {"skip_samples", skip_samples},
          {"skip_s", double(skip_samples) * dt_s},
          {"u_sigma_fps", u_sigma_fps},
          {"design_rate_per_hour", design_rate_per_hour}};
}

namespace {

/// lti_response over realizations [r0, r1), in 16-lane groups with the state in registers
/// (kernels::lti_group, the same bits) where the model fits and the rows hold whole groups (r0
/// and ld multiples of 16: the lanes up to r1 rounded up are padding of the block, written too).
void lti_range(const kernels::LtiMatrices& mats, const float* const* in, float* const* out,
               std::int64_t n_samples, std::int64_t ld, std::int64_t r0, std::int64_t r1, double* x,
               double* next) {
  if (!kernels::lti_group_supported(mats) || r0 % 16 != 0 || ld % 16 != 0) {
    kernels::lti_response(mats, in, out, n_samples, ld, r0, r1, x, next);
    return;
  }
  const kernels::CpuArch arch = kernels::default_cpu_arch();
  std::vector<const float*> gin(std::size_t(mats.m));
  std::vector<float*> gout(std::size_t(mats.p));
  for (std::int64_t q = r0; q < r1; q += 16) {
    for (int j = 0; j < mats.m; ++j) gin[std::size_t(j)] = in[j] + q;
    for (int i = 0; i < mats.p; ++i) gout[std::size_t(i)] = out[i] + q;
    kernels::LtiGroupArgs a;
    a.s = &mats;
    a.in = gin.data();
    a.out = gout.data();
    a.n_samples = n_samples;
    a.ld = ld;
    a.x = x + q;
    a.x_ld = ld;
    kernels::lti_group(arch, a);
  }
}

}  // namespace

void run_loads_response_range(const LoadsModel& model, const BatchView<float>& gusts,
                              std::int64_t r0, std::int64_t r1, float* const* out) {
  const DiscreteStateSpace& d = model.discrete;
  const kernels::LtiMatrices mats{d.n_states,      d.n_inputs,  d.n_outputs, d.Phi.data(),
                                  d.Gamma0.data(), d.Gamma1.data(), d.C.data(), d.D.data()};
  std::vector<const float*> in;
  for (Component g : model.inputs) {
    if (!gusts[g]) throw Error(Errc::invalid_input, "loads.inputs", "gust input not generated");
    in.push_back(gusts[g]);
  }
  // state and scratch rows of ld doubles (the kernel's layout); only [r0, r1) is touched
  const std::int64_t ld = gusts.ld;
  std::vector<double> x(static_cast<std::size_t>(d.n_states * ld), 0.0), next(x.size());
  lti_range(mats, in.data(), out, gusts.n_samples, ld, r0, r1, x.data(), next.data());
}

void run_loads_response_piece(const LoadsModel& model, const BatchView<float>& gusts,
                              const BatchView<float>* prev, std::int64_t r0, std::int64_t r1,
                              float* const* out, double* x) {
  const DiscreteStateSpace& d = model.discrete;
  const kernels::LtiMatrices mats{d.n_states,      d.n_inputs,  d.n_outputs, d.Phi.data(),
                                  d.Gamma0.data(), d.Gamma1.data(), d.C.data(), d.D.data()};
  const std::int64_t ld = gusts.ld;
  std::vector<const float*> in;
  for (Component g : model.inputs) {
    if (!gusts[g] || (prev && !(*prev)[g]))
      throw Error(Errc::invalid_input, "loads.inputs", "gust input not generated");
    in.push_back(gusts[g]);
  }
  std::vector<double> next(static_cast<std::size_t>(d.n_states * ld));
  if (prev) {
    // The step x_{n0-1} -> x_{n0} needs g_{n0-1} and g_{n0} (first-order hold): a two-sample run
    // of the same kernel over [sample n0 - 1, sample n0] (its outputs dropped).
    std::vector<float> pair(static_cast<std::size_t>(2 * ld * d.n_inputs)),
        dropped(static_cast<std::size_t>(2 * ld * d.n_outputs));
    std::vector<const float*> in2;
    std::vector<float*> out2;
    for (int j = 0; j < d.n_inputs; ++j) {
      float* p = pair.data() + std::size_t(2 * ld * j);
      std::copy((*prev)[model.inputs[std::size_t(j)]], (*prev)[model.inputs[std::size_t(j)]] + ld, p);
      std::copy(in[std::size_t(j)], in[std::size_t(j)] + ld, p + ld);
      in2.push_back(p);
    }
    for (int i = 0; i < d.n_outputs; ++i) out2.push_back(dropped.data() + std::size_t(2 * ld * i));
    lti_range(mats, in2.data(), out2.data(), 2, ld, r0, r1, x, next.data());
  }
  lti_range(mats, in.data(), out, gusts.n_samples, ld, r0, r1, x, next.data());
}

void run_loads_response(const LoadsModel& model, const BatchView<float>& gusts, std::int64_t count,
                        float* const* out) {
  for (Component g : model.inputs)
    if (!gusts[g]) throw Error(Errc::invalid_input, "loads.inputs", "gust input not generated");
  // Groups of 64 realizations: state and scratch of a group stay in L1 across the samples.
  constexpr std::int64_t group = 64;
  const std::int64_t groups = (count + group - 1) / group;
#pragma omp parallel for schedule(static)
  for (std::int64_t gi = 0; gi < groups; ++gi)
    run_loads_response_range(model, gusts, gi * group, std::min(count, (gi + 1) * group), out);
}

}  // namespace gustmc
