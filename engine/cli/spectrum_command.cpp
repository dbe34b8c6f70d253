// `gustmc spectrum`: sigma and L at a spec point, the power each tail policy drops, and the
// equal-power segment table (CSV) for u, v, w, p.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "gustmc/equal_power_segmentation.hpp"
#include "gustmc/error.hpp"
#include "gustmc/mil_spec.hpp"
#include "gustmc/spectrum.hpp"
#include "gustmc/units.hpp"

namespace gustmc::cli {
namespace {

// pi / Dx for Dx = 10 ft (Beal's test case): the upper bound shown when --omega-max is not given.
constexpr double report_omega_max = 3.141592653589793 / 10.0;

struct SpectrumArgs {
  std::string model = "von-karman", spec = "mil-f-8785c", vk_constant = "spec";
  std::optional<double> altitude_ft, altitude_m, airspeed_fps, airspeed_mps, wingspan_ft,
      wingspan_m, sigma_fps, sigma_mps, w20_kt, probability;
  double fraction = 0.01, psd_fraction = 0.04;
  std::optional<double> omega_max;
  std::string tail = "drop-last";
  bool rescale = false;
  std::vector<std::string> components{"u", "v", "w", "p"};
  std::string csv;
};

double pick(const std::optional<double>& imperial, const std::optional<double>& metric,
            double (*convert)(double), double fallback, const char* field) {
  if (imperial && metric)
    throw Error(Errc::invalid_input, field, "give the ft-based or the metric flag, not both");
  if (metric) return convert(*metric);
  return imperial.value_or(fallback);
}

int run_spectrum(const SpectrumArgs& a) {
  TurbulenceInput in;
  in.model = parse_model(a.model, "--model");
  in.spec = parse_spec(a.spec, "--spec");
  if (a.vk_constant == "spec")
    in.vk_constant = VonKarmanConstant::spec_1339;
  else if (a.vk_constant == "exact")
    in.vk_constant = VonKarmanConstant::exact;
  else
    throw Error(Errc::invalid_input, "--vk-constant",
                "unknown value '" + a.vk_constant + "' (allowed: spec, exact)");
  in.altitude_ft = pick(a.altitude_ft, a.altitude_m, units::ft_from_m, 5000.0, "--altitude");
  in.airspeed_fps = pick(a.airspeed_fps, a.airspeed_mps, units::fps_from_mps, 500.0, "--airspeed");
  in.wingspan_ft = pick(a.wingspan_ft, a.wingspan_m, units::ft_from_m, 100.0, "--wingspan");
  if (a.sigma_fps || a.sigma_mps)
    in.sigma_fps = pick(a.sigma_fps, a.sigma_mps, units::fps_from_mps, 0.0, "--sigma");
  in.w20_kt = a.w20_kt;
  in.probability = a.probability;
  if (!in.sigma_fps && !in.w20_kt && !in.probability) in.probability = 1e-3;  // moderate

  const TurbulenceParameters tp = turbulence_parameters(in);
  SegmentationOptions opt;
  opt.fraction = a.fraction;
  opt.tail = parse_tail_policy(a.tail, "--tail");
  opt.psd_fraction = a.psd_fraction;
  if (a.omega_max) opt.omega_max_rad_per_ft = *a.omega_max;
  opt.rescale_to_full_variance = a.rescale;
  if (opt.tail == TailPolicy::upper_bound && !a.omega_max)
    throw Error(Errc::invalid_input, "--omega-max", "required by --tail upper-bound (rad/ft)");

  std::vector<Component> comps;
  for (const auto& c : a.components) {
    const Component comp = parse_component(c, "--components");
    if (std::find(comps.begin(), comps.end(), comp) != comps.end())
      throw Error(Errc::invalid_input, "--components", "'" + c + "' is given twice");
    comps.push_back(comp);
  }

  std::FILE* info = a.csv == "-" ? stderr : stdout;
  std::fprintf(info,
               "gustmc spectrum: %s, %s, h = %g ft AGL (%s altitude), V = %g ft/s, b = %g ft\n",
               std::string(model_name(tp.model)).c_str(), std::string(spec_name(tp.spec)).c_str(),
               tp.altitude_ft, std::string(regime_name(tp.regime)).c_str(), tp.airspeed_fps,
               tp.wingspan_ft);
  std::fprintf(info, "  sigma_u = %.4f  sigma_v = %.4f  sigma_w = %.4f ft/s\n", tp.sigma_u_fps,
               tp.sigma_v_fps, tp.sigma_w_fps);
  std::fprintf(info, "  L_u = %.2f  L_v = %.2f  L_w = %.2f ft (%s convention)\n", tp.L_u_ft,
               tp.L_v_ft, tp.L_w_ft, std::string(spec_name(tp.spec)).c_str());
  std::fprintf(info, "  f = %g (%d segments); power not represented by the retained terms:\n",
               opt.fraction, static_cast<int>(std::lround(1.0 / opt.fraction)));
  std::fprintf(info, "  %-4s %-12s %14s %12s %12s %14s\n", "comp", "policy", "variance",
               "terms", "dropped", "omega_end");
  std::vector<Segmentation> tables;
  for (Component c : comps) {
    const ComponentSpectrum s = ComponentSpectrum::make(c, tp);
    for (TailPolicy p : {TailPolicy::drop_last, TailPolicy::upper_bound, TailPolicy::psd_fraction}) {
      SegmentationOptions o = opt;
      o.tail = p;
      // Without --omega-max the report uses the Nyquist frequency of Beal's 10-ft step.
      if (p == TailPolicy::upper_bound && !a.omega_max) o.omega_max_rad_per_ft = report_omega_max;
      const Segmentation seg = equal_power_segmentation(s, o);
      std::fprintf(info, "  %-4s %-12s %14.6g %12zu %11.4f%% %14.6g\n",
                   std::string(component_name(c)).c_str(),
                   std::string(tail_policy_name(p)).c_str(), seg.total_power, seg.terms(),
                   100.0 * (1.0 - seg.retained_power / seg.total_power), seg.omega_end);
    }
    tables.push_back(equal_power_segmentation(s, opt));
  }
  if (!a.csv.empty()) {
    std::ofstream file;
    std::ostream* os = &std::cout;
    if (a.csv != "-") {
      file.open(a.csv);
      if (!file) throw Error(Errc::io, "--csv", "cannot open '" + a.csv + "' for writing");
      os = &file;
    }
    *os << "component,segment,omega_lo,omega_hi,omega_centroid,amplitude,power\n";
    os->precision(17);
    for (const Segmentation& seg : tables)
      for (std::size_t k = 0; k < seg.segments.size(); ++k) {
        const Segment& g = seg.segments[k];
        *os << component_name(seg.component) << ',' << k << ',' << g.omega_lo << ',' << g.omega_hi
            << ',' << g.omega_centroid << ',' << seg.amplitude << ',' << g.power << '\n';
      }
    if (!*os) throw Error(Errc::io, "--csv", "write failed for '" + a.csv + "'");
    if (a.csv != "-")
      std::fprintf(info, "  segment table (rad/ft; amplitude in ft/s or rad/s) written to %s\n",
                   a.csv.c_str());
  }
  return 0;
}

}  // namespace

void add_spectrum_command(CLI::App& app) {
  auto args = std::make_shared<SpectrumArgs>();
  CLI::App* sub = app.add_subcommand(
      "spectrum", "sigma, L and the equal-power segment table at a MIL-F-8785C spec point");
  sub->add_option("--model", args->model, "dryden | von-karman")->capture_default_str();
  sub->add_option("--spec", args->spec, "mil-f-8785c | mil-hdbk-1797")->capture_default_str();
  sub->add_option("--vk-constant", args->vk_constant,
                  "von Karman a/L: spec (1.339) | exact (1.3389853)")
      ->capture_default_str();
  auto* alt = sub->add_option("--altitude", args->altitude_ft, "height above ground [ft] (default 5000)");
  sub->add_option("--altitude-m", args->altitude_m, "height above ground [m]")->excludes(alt);
  auto* vel = sub->add_option("--airspeed", args->airspeed_fps, "true airspeed [ft/s] (default 500)");
  sub->add_option("--airspeed-mps", args->airspeed_mps, "true airspeed [m/s]")->excludes(vel);
  auto* span = sub->add_option("--wingspan", args->wingspan_ft, "wingspan b [ft] (default 100)");
  sub->add_option("--wingspan-m", args->wingspan_m, "wingspan b [m]")->excludes(span);
  auto* sig = sub->add_option("--sigma", args->sigma_fps, "sigma_w directly [ft/s]");
  sub->add_option("--sigma-mps", args->sigma_mps, "sigma_w directly [m/s]")->excludes(sig);
  sub->add_option("--w20", args->w20_kt, "wind speed at 20 ft [kt] (low altitude intensity)");
  sub->add_option("--probability", args->probability,
                  "probability of exceedance: 2e-1 1e-1 1e-2 1e-3 1e-4 1e-5 1e-6 (default 1e-3 "
                  "when no intensity is given)");
  sub->add_option("--fraction,-f", args->fraction, "power fraction per segment f (1/f integer)")
      ->capture_default_str();
  sub->add_option("--tail", args->tail, "drop-last | upper-bound | psd-fraction")
      ->capture_default_str();
  sub->add_option("--omega-max", args->omega_max,
                  "upper bound frequency [rad/ft] for --tail upper-bound (the report shows "
                  "upper-bound at pi/10 ft = 0.314 rad/ft when it is not given)");
  sub->add_option("--psd-fraction", args->psd_fraction, "cutoff Phi/Phi_max (psd-fraction)")
      ->capture_default_str();
  sub->add_flag("--rescale", args->rescale, "scale A so the retained terms carry the full sigma^2");
  sub->add_option("--components", args->components, "components to tabulate (u v w p q r)")
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--csv", args->csv, "write the segment table as CSV to FILE ('-' = stdout)");
  on_run(sub, [args] { return run_spectrum(*args); });
}

}  // namespace gustmc::cli
