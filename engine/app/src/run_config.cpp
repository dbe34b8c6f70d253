// resolve_run_config: the keys of a run resolved, in dependency order, into a validated RunConfig.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>

#include "config_reader.hpp"
#include "gustmc/error.hpp"
#include "gustmc/run_config.hpp"
#include "gustmc/units.hpp"

namespace gustmc {
namespace {

void require_finite_positive(double v, const std::string& key) {
  require(std::isfinite(v) && v > 0, key, v, "(0, inf)");
}

// MIL-F-8785C / MIL-HDBK-1797 inputs (one spelling per quantity) and the spec point they give.
void resolve_turbulence(const Reader& r, RunConfig& c) {
  TurbulenceInput& in = c.turbulence;
  in.model = parse_model(r.string("turbulence.model"));
  in.spec = parse_spec(r.string("turbulence.spec"));
  in.vk_constant = parse_name(vk_constant_names, r.string("turbulence.vk_constant"), "turbulence.vk_constant");
  in.altitude_ft = r.pick({{"turbulence.altitude_ft", 1.0}, {"turbulence.altitude_m", units::ft_per_m}});
  in.airspeed_fps =
      r.pick({{"turbulence.airspeed_fps", 1.0}, {"turbulence.airspeed_mps", units::fps_per_mps}});
  in.wingspan_ft = r.pick({{"turbulence.wingspan_ft", 1.0}, {"turbulence.wingspan_m", units::ft_per_m}});
  if (r.given("turbulence.sigma_fps") || r.given("turbulence.sigma_mps"))
    in.sigma_fps =
        r.pick({{"turbulence.sigma_fps", 1.0}, {"turbulence.sigma_mps", units::fps_per_mps}});
  if (r.given("turbulence.w20_kt")) in.w20_kt = r.number("turbulence.w20_kt");
  // The default probability applies only when no other intensity input is given.
  if (r.given("turbulence.probability") || (!in.sigma_fps && !in.w20_kt))
    in.probability = r.number("turbulence.probability");
  if (in.sigma_fps && (in.w20_kt || r.given("turbulence.probability")))
    throw Error(Errc::invalid_input, "turbulence.sigma_fps",
                "give sigma directly or w20_kt / probability, not both");
  c.parameters = turbulence_parameters(in);  // validates altitude, airspeed, wingspan, intensity
}

// The generator's method and parameters, each checked against its range.
void resolve_generator(const Reader& r, RunConfig& c) {
  GeneratorSettings& g = c.generator;
  // Unless a method is given, Dryden turbulence gets its exact filters (MIL-F-8785C §3.7.2.2
  // forming filters discretized exactly), von Karman the sum of sinusoids.
  g.method = r.given("generator.method") ? parse_method(r.string("generator.method"))
             : c.turbulence.model == Model::dryden ? Method::dryden_exact
                                                   : parse_method(r.string("generator.method"));
  g.fraction = r.number("generator.fraction");
  require(std::isfinite(g.fraction) && g.fraction >= 1e-6 && g.fraction <= 0.5,
          "generator.fraction", g.fraction, "[1e-6, 0.5]");
  g.terms = r.integer("generator.terms");
  if (g.terms > 0 && r.given("generator.fraction"))
    throw Error(Errc::invalid_input, "generator.terms",
                "give generator.terms > 0 or generator.fraction, not both (both set the number "
                "of SoS terms)");
  require(g.terms >= 0 && g.terms <= 1000000, "generator.terms", static_cast<double>(g.terms),
          "[0, 10^6]");
  g.tail = parse_tail_policy(r.string("generator.tail_policy"));
  g.omega_max_rad_per_ft = r.number("generator.omega_max_rad_per_ft");
  require(std::isfinite(g.omega_max_rad_per_ft) && g.omega_max_rad_per_ft >= 0,
          "generator.omega_max_rad_per_ft", g.omega_max_rad_per_ft, "[0, inf) rad/ft");
  g.psd_fraction = r.number("generator.psd_fraction");
  require(g.psd_fraction > 0 && g.psd_fraction < 1, "generator.psd_fraction", g.psd_fraction,
          "(0, 1)");
  g.rescale = r.boolean("generator.rescale");
  g.precision = parse_name(config_precision_names, r.string("generator.precision"), "generator.precision");
  g.tolerance_rad = r.number("generator.tolerance_rad");
  require(g.tolerance_rad > 0 && g.tolerance_rad <= 3.141592653589793, "generator.tolerance_rad",
          g.tolerance_rad, "(0, pi] rad");
  g.anchor_interval = r.integer("generator.anchor_interval");
  require(g.anchor_interval == 0 ||
              (g.anchor_interval >= 2 && g.anchor_interval <= 256 &&
               (g.anchor_interval & (g.anchor_interval - 1)) == 0),
          "generator.anchor_interval", static_cast<double>(g.anchor_interval),
          "{0, 2, 4, ..., 256}");
  g.frequency_mode = parse_name(frequency_mode_names, r.string("generator.frequency_mode"),
                                "generator.frequency_mode");
  g.arch = parse_name(config_arch_names, r.string("generator.arch"), "generator.arch");
  g.backend = parse_name(backend_names, r.string("generator.backend"), "generator.backend");
  g.rate_method = parse_name(rate_method_names, r.string("generator.rate_method"), "generator.rate_method");
  g.rate_signs = parse_name(rate_signs_names, r.string("generator.rate_signs"), "generator.rate_signs");
  g.vertical_tail_arm_ft = r.number("generator.vertical_tail_arm_ft");
  require(std::isfinite(g.vertical_tail_arm_ft) && g.vertical_tail_arm_ft >= 0,
          "generator.vertical_tail_arm_ft", g.vertical_tail_arm_ft, "[0, inf) ft");
  g.horizontal_tail_arm_ft = r.number("generator.horizontal_tail_arm_ft");
  require(std::isfinite(g.horizontal_tail_arm_ft) && g.horizontal_tail_arm_ft >= 0,
          "generator.horizontal_tail_arm_ft", g.horizontal_tail_arm_ft, "[0, inf) ft");
  g.canard = r.boolean("generator.canard");
}

// run.components: a set, in the canonical order u v w p q r.
void resolve_components(const Reader& r, RunConfig& c) {
  std::set<Component> seen;
  for (const std::string& name : r.list("run.components")) {
    const Component comp = parse_component(name, "run.components");
    if (!seen.insert(comp).second)
      throw Error(Errc::invalid_input, "run.components", "'" + name + "' is listed twice");
  }
  if (seen.empty()) throw Error(Errc::invalid_input, "run.components", "the list is empty");
  c.components.assign(seen.begin(), seen.end());  // canonical order u v w p q r
}

// Dx, the record length and its samples, the range of realizations, seed, blocks and threads.
void resolve_sampling(const Reader& r, RunConfig& c) {
  GeneratorSettings& g = c.generator;

  const double V = c.turbulence.airspeed_fps;
  double& dx = c.grid.dx_ft;
  dx = r.pick({{"run.dx_ft", 1.0}, {"run.dx_m", units::ft_per_m}, {"run.dt_s", V}});
  require_finite_positive(dx, "run.dx_ft");
  c.length_ft =
      r.pick({{"run.length_ft", 1.0}, {"run.length_m", units::ft_per_m}, {"run.duration_s", V}});
  require_finite_positive(c.length_ft, "run.length_ft");
  const double n = std::round(c.length_ft / dx);
  require(n >= 2 && n <= 1e9, "run.length_ft", c.length_ft,
          "[2 Dx, 10^9 Dx] (samples = length / Dx = " + format_number(n) + ")");
  c.grid.samples = static_cast<std::int64_t>(n);
  // The default band edge: half the Nyquist frequency, so that the top term (whose centroid lies
  // inside [0, omega_max]) is resolved by several samples per period.
  if (g.tail == TailPolicy::upper_bound && g.omega_max_rad_per_ft == 0)
    g.omega_max_rad_per_ft = 3.141592653589793 / (2 * dx);

  c.realizations = r.integer("run.realizations");
  require(c.realizations >= 1 && c.realizations < (std::int64_t{1} << 40), "run.realizations",
          static_cast<double>(c.realizations), "[1, 2^40)");
  const std::int64_t first = r.integer("run.first_realization");
  // first <= 2^48 - realizations: no sum that could overflow (realizations < 2^40).
  require(first >= 0 && first <= (std::int64_t{1} << 48) - c.realizations, "run.first_realization",
          static_cast<double>(first), "[0, 2^48 - realizations]");
  c.first_realization = static_cast<std::uint64_t>(first);
  const std::int64_t seed = r.integer("run.seed");
  require(seed >= 0, "run.seed", static_cast<double>(seed), "[0, 2^63)");
  c.seed = static_cast<std::uint64_t>(seed);
  c.block_realizations = r.integer("run.block_realizations");
  require(c.block_realizations >= 0 && c.block_realizations <= (1 << 24), "run.block_realizations",
          static_cast<double>(c.block_realizations), "[0, 2^24]");
  const std::int64_t threads = r.integer("run.threads");
  require(threads >= 0 && threads <= 4096, "run.threads", static_cast<double>(threads), "[0, 4096]");
  c.threads = static_cast<int>(threads);
}

void resolve_output(const Reader& r, RunConfig& c) {
  OutputSettings& o = c.output;
  o.path = r.string("output.path");
  if (o.path.empty()) throw Error(Errc::invalid_input, "output.path", "is empty");
  o.chunk_mib = r.number("output.chunk_mib");
  require(o.chunk_mib >= 0.0625 && o.chunk_mib <= 1024, "output.chunk_mib", o.chunk_mib,
          "[0.0625, 1024] MiB");
  o.compression = parse_name(compression_names, r.string("output.compression"), "output.compression");
  const std::int64_t level = r.integer("output.deflate_level");
  require(level >= 1 && level <= 9, "output.deflate_level", static_cast<double>(level), "[1, 9]");
  o.deflate_level = static_cast<int>(level);
  o.shuffle = r.boolean("output.shuffle");
  o.fsync = r.boolean("output.fsync");
  o.store = parse_name(store_names, r.string("output.store"), "output.store");
  o.keep_histories = r.integer("output.keep_histories");
  require(o.keep_histories >= 0 && o.keep_histories <= c.realizations, "output.keep_histories",
          static_cast<double>(o.keep_histories), "[0, run.realizations]");
}

void resolve_analysis(const Reader& r, RunConfig& c) {
  AnalysisSettings& an = c.analysis;
  an.enabled = r.boolean("analysis.enabled");
  if (c.output.store == OutputSettings::Store::statistics && !an.enabled)
    throw Error(Errc::invalid_input, "analysis.enabled",
                "false with output.store = statistics would store nothing");
  an.levels_sigma = r.numbers("analysis.levels_sigma");
  for (double y : an.levels_sigma)
    require(std::isfinite(y) && y >= 0 && y <= 20, "analysis.levels_sigma", y, "[0, 20] sigma");
  an.welch_segment = r.integer("analysis.welch_segment");
  if (an.welch_segment == -1) {
    an.welch_segment = 0;  // no PSD
  } else if (an.welch_segment == 0) {  // auto: 1024, or for short records the longest power of two
    an.welch_segment = 1024;
    while (an.welch_segment > c.grid.samples) an.welch_segment /= 2;
    if (an.welch_segment < 8) an.welch_segment = 0;  // no PSD
  } else if (an.enabled) {
    require(an.welch_segment >= 8 && an.welch_segment % 2 == 0 && an.welch_segment <= c.grid.samples,
            "analysis.welch_segment", static_cast<double>(an.welch_segment),
            "even values in [8, samples = " + std::to_string(c.grid.samples) + "]");
  }
  an.max_lag = r.integer("analysis.max_lag");
  if (an.max_lag == -1) an.max_lag = std::min<std::int64_t>(256, c.grid.samples - 1);
  require(an.max_lag >= 0 && an.max_lag < c.grid.samples, "analysis.max_lag",
          static_cast<double>(an.max_lag), "[0, samples - 1]");
  an.acov_realizations = r.integer("analysis.acov_realizations");
  require(an.acov_realizations >= 0, "analysis.acov_realizations",
          static_cast<double>(an.acov_realizations), "[0, inf) (0 = all)");
  an.psd_realizations = r.integer("analysis.psd_realizations");
  require(an.psd_realizations >= 0, "analysis.psd_realizations",
          static_cast<double>(an.psd_realizations), "[0, inf) (0 = all)");
  an.flight_length_ft = r.number("analysis.flight_length_ft");
  require(std::isfinite(an.flight_length_ft) && an.flight_length_ft >= 0,
          "analysis.flight_length_ft", an.flight_length_ft, "[0, inf) ft");
}

void resolve_loads(const Reader& r, RunConfig& c) {
  LoadsSettings& ld = c.loads;
  const std::string& model = r.string("loads.model");
  ld.model = parse_name(loads_model_names, model, "loads.model");
  if (ld.model != LoadsModelKind::none && c.generator.method == Method::test_pattern)
    throw Error(Errc::invalid_input, "loads.model",
                "'" + model + "' needs a turbulence spectrum (generator.method = test-pattern has "
                "none); set loads.model = none");
  const std::int64_t states = r.integer("loads.states");
  require(states >= 0 && states <= 64, "loads.states", static_cast<double>(states), "[0, 64]");
  ld.states = states;
  ld.A = r.numbers("loads.A");
  ld.B = r.numbers("loads.B");
  ld.C = r.numbers("loads.C");
  ld.D = r.numbers("loads.D");
  ld.numerator = r.numbers("loads.numerator");
  ld.denominator = r.numbers("loads.denominator");
  ld.inputs.clear();
  for (const std::string& name : r.list("loads.inputs")) ld.inputs.push_back(parse_component(name, "loads.inputs"));
  ld.outputs = r.list("loads.outputs");
  ld.output_units = r.list("loads.output_units");
  ld.u_sigma_fps = r.number("loads.u_sigma_fps");
  require(std::isfinite(ld.u_sigma_fps) && ld.u_sigma_fps >= 0, "loads.u_sigma_fps",
          ld.u_sigma_fps, "[0, inf) ft/s");
  ld.design_rate_per_hour = r.number("loads.design_rate_per_hour");
  require(std::isfinite(ld.design_rate_per_hour) && ld.design_rate_per_hour > 0,
          "loads.design_rate_per_hour", ld.design_rate_per_hour, "(0, inf) per hour");
  ld.skip_s = r.number("loads.skip_s");
  require(std::isfinite(ld.skip_s), "loads.skip_s", ld.skip_s, "finite seconds (< 0: automatic)");
  ld.store_histories = r.boolean("loads.store_histories");
  if (ld.model != LoadsModelKind::none)
    for (Component in : ld.inputs)
      if (std::find(c.components.begin(), c.components.end(), in) == c.components.end())
        throw Error(Errc::invalid_input, "loads.inputs",
                    "'" + std::string(component_name(in)) + "' drives loads.model = '" + model +
                        "' but is not in run.components (set loads.model = none for no loads model)");
}

// CS-25.341(a) discrete gusts: directions, the gradient sweep, U_ref and F_g inputs.
void resolve_discrete_gust(const Reader& r, RunConfig& c) {
  DiscreteGustSettings& d = c.discrete_gust;
  d.directions.clear();
  for (const std::string& name : r.list("discrete_gust.directions")) {
    const GustDirection dir = parse_name(gust_direction_names, name, "discrete_gust.directions");
    if (std::find(d.directions.begin(), d.directions.end(), dir) != d.directions.end())
      throw Error(Errc::invalid_input, "discrete_gust.directions", "'" + name + "' is listed twice");
    d.directions.push_back(dir);
  }
  if (d.directions.empty()) throw Error(Errc::invalid_input, "discrete_gust.directions", "the list is empty");
  d.gradients_ft = r.numbers("discrete_gust.gradients_ft");
  for (double h : d.gradients_ft)
    require(std::isfinite(h) && h >= kGustGradientMinFt && h <= kGustGradientMaxFt,
            "discrete_gust.gradients_ft", h, "[30, 350] ft (CS-25.341(a)(3))");
  if (!d.gradients_ft.empty() && r.given("discrete_gust.gradient_count"))
    throw Error(Errc::invalid_input, "discrete_gust.gradient_count",
                "give discrete_gust.gradients_ft or discrete_gust.gradient_count, not both (both "
                "set the gradients swept)");
  const std::int64_t n = r.integer("discrete_gust.gradient_count");
  require(n >= 2 && n <= 10000, "discrete_gust.gradient_count", double(n), "[2, 10000]");
  d.gradient_count = int(n);
  d.refine = r.boolean("discrete_gust.refine");
  d.speed = parse_name(gust_speed_names, r.string("discrete_gust.speed"), "discrete_gust.speed");
  d.u_ref_eas_fps = r.number("discrete_gust.u_ref_eas_fps");
  require(std::isfinite(d.u_ref_eas_fps) && d.u_ref_eas_fps >= 0, "discrete_gust.u_ref_eas_fps",
          d.u_ref_eas_fps, "[0, inf) ft/s EAS (0: CS-25.341(a)(5))");
  d.f_g = r.number("discrete_gust.f_g");
  require(std::isfinite(d.f_g) && d.f_g >= 0 && d.f_g <= 1, "discrete_gust.f_g", d.f_g,
          "[0, 1] (0: CS-25.341(a)(6) from the weights)");
  auto optional = [&](const char* key) { return r.given(key) ? r.number(key) : 0.0; };
  d.profile.max_operating_altitude_ft = optional("discrete_gust.zmo_ft");
  d.profile.max_landing_weight_lb = optional("discrete_gust.mlw_lb");
  d.profile.max_takeoff_weight_lb = optional("discrete_gust.mtow_lb");
  d.profile.max_zero_fuel_weight_lb = optional("discrete_gust.mzfw_lb");
  const bool any_weight = r.given("discrete_gust.zmo_ft") || r.given("discrete_gust.mlw_lb") ||
                          r.given("discrete_gust.mtow_lb") || r.given("discrete_gust.mzfw_lb");
  if (d.f_g > 0 && any_weight)
    throw Error(Errc::invalid_input, "discrete_gust.f_g",
                "give F_g directly or the weights and Z_mo it follows from, not both");
  if (any_weight) (void)cs25_flight_profile_alleviation(0.0, d.profile);  // every weight in range
  d.dt_s = r.number("discrete_gust.dt_s");
  require(std::isfinite(d.dt_s) && d.dt_s >= 0, "discrete_gust.dt_s", d.dt_s, "[0, inf) s (0: automatic)");
  c.discrete_gust_path = r.string("discrete_gust.path");
  if (c.discrete_gust_path.empty()) throw Error(Errc::invalid_input, "discrete_gust.path", "is empty");
}

// Provenance: every key that has a value (given or default), under its own name.
void record_inputs(const Reader& r, RunConfig& c) {
  for (const ConfigKey& k : run_config_keys()) {
    if (k.default_toml.empty() && !r.given(k.name)) continue;
    if (k.name == "turbulence.probability" && !c.turbulence.probability) continue;
    // A defaulted key whose quantity was given in another spelling (altitude_m, dt_s, ...) is
    // left out, so that the recorded inputs resolve to the same run again (gustmc analyze).
    static const std::vector<std::vector<std::string>> spellings = {
        {"turbulence.altitude_ft", "turbulence.altitude_m"},
        {"turbulence.airspeed_fps", "turbulence.airspeed_mps"},
        {"turbulence.wingspan_ft", "turbulence.wingspan_m"},
        {"run.dx_ft", "run.dx_m", "run.dt_s"},
        {"run.length_ft", "run.length_m", "run.duration_s"}};
    bool respelled = false;
    for (const auto& group : spellings)
      if (group.front() == k.name && !r.given(k.name))
        for (const std::string& alt : group) respelled |= alt != k.name && r.given(alt);
    if (respelled) continue;
    Attribute a{k.name, 0.0};
    if (k.name == "generator.method") {  // the method run, which may follow turbulence.model
      a.value = std::string(method_name(c.generator.method));
      c.inputs.push_back(std::move(a));
      continue;
    }
    std::visit(
        [&](const auto& x) {
          using T = std::decay_t<decltype(x)>;
          if constexpr (std::is_same_v<T, bool>) a.value = std::int64_t{x};
          else if constexpr (std::is_same_v<T, std::vector<double>>) a.value = x;
          else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
            std::string s;
            for (const auto& e : x) append_item(s, e, ",");
            a.value = s;
          } else a.value = x;
        },
        r.raw(k.name));
    c.inputs.push_back(std::move(a));
  }
}

}  // namespace

RunConfig resolve_run_config(const RunSettings& settings) {
  const Reader r(settings);
  RunConfig c;
  resolve_turbulence(r, c);
  resolve_generator(r, c);
  resolve_components(r, c);
  resolve_sampling(r, c);
  resolve_output(r, c);
  resolve_analysis(r, c);
  resolve_loads(r, c);
  resolve_discrete_gust(r, c);
  record_inputs(r, c);
  return c;
}

std::pair<std::uint64_t, std::int64_t> parse_realization_range(std::string_view range) {
  const auto colon = range.find(':');
  auto bad = [&] {
    return Error(Errc::invalid_input, "--realizations",
                 "'" + std::string(range) + "' is not A:B with 0 <= A < B < 2^48");
  };
  if (colon == std::string_view::npos) throw bad();
  std::uint64_t a = 0, b = 0;
  const char* p = range.data();
  auto ra = std::from_chars(p, p + colon, a);
  auto rb = std::from_chars(p + colon + 1, p + range.size(), b);
  if (ra.ec != std::errc{} || ra.ptr != p + colon || rb.ec != std::errc{} ||
      rb.ptr != p + range.size() || !(a < b) || b >= (std::uint64_t{1} << 48))
    throw bad();
  return {a, static_cast<std::int64_t>(b - a)};
}

}  // namespace gustmc
