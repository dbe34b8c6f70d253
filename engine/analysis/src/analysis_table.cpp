// format_analysis_table: the short table `gustmc run` and `gustmc analyze` print.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "gustmc/analysis_results.hpp"

namespace gustmc {

std::string format_analysis_table(const AnalysisResults& r) {
  std::ostringstream o;
  char b[512];
  std::snprintf(b, sizeof b,
                "analysis: %lld realizations x %lld samples, Dx = %g ft (dt = %.4g s at V = %g ft/s), "
                "%s\n",
                (long long)r.realizations, (long long)r.samples, r.dx_ft, r.dx_ft / r.airspeed_fps,
                r.airspeed_fps, std::string(method_name(r.method)).c_str());
  o << b;
  std::snprintf(b, sizeof b, "  %-9s %11s %11s %11s %7s %7s %7s  %10s %10s %8s  %s\n", "channel",
                "sigma_hat", "sigma_gen", "sigma_spec", "ratio", "skew", "kurt", "N0_hat/s",
                "N0_Rice/s", "N3/Rice", "unit");
  o << b;
  for (const ChannelResult& c : r.channels) {
    const double V = r.airspeed_fps;
    double n0 = NAN, n3 = NAN;
    for (std::size_t k = 0; k < c.levels.size(); ++k) {
      const double h = c.levels[k] / c.model.sigma_expected;
      if (h == 0) n0 = c.rate_up_per_ft[k] * V;
      if (std::fabs(h - 3.0) < 1e-9) n3 = c.rate_up_per_ft[k] / c.rate_discrete_per_ft[k];
    }
    std::snprintf(b, sizeof b, "  %-9s %11.5g %11.5g %11.5g %7.4f %7.3f %7.3f  %10.4g %10.4g %8.3f  %s\n",
                  c.model.name.c_str(), c.sigma_hat, c.model.sigma_expected, c.model.sigma_spec,
                  c.sigma_hat / c.model.sigma_expected, c.skewness, c.kurtosis, n0,
                  c.model.n0_rice_per_ft() * V, n3, c.model.unit.c_str());
    o << b;
  }
  o << "  (sigma_gen: the variance the generator is built to produce; N0_Rice: Rice's N0 over "
       "[0, band] of the spectrum; N3/Rice: up-crossings of +3 sigma counted / the sampled-Gaussian "
       "prediction)\n";
  {  // exceedance per hour of flight at levels in each channel's unit (y = k sigma_gen)
    const double per_hour = r.airspeed_fps * 3600.0;  // per ft x ft/s x 3600 s/h
    auto index_of = [](const ChannelResult& c, double k) -> std::ptrdiff_t {
      for (std::size_t i = 0; i < c.levels.size(); ++i)
        if (std::fabs(c.levels[i] / c.model.sigma_expected - k) < 1e-9) return std::ptrdiff_t(i);
      return -1;
    };
    std::vector<double> ks;
    for (double k : {1.0, 2.0, 3.0, 4.0})
      for (const ChannelResult& c : r.channels)
        if (index_of(c, k) >= 0) {
          ks.push_back(k);
          break;
        }
    if (!ks.empty()) {
      std::snprintf(b, sizeof b,
                    "  exceedance: up-crossings of +y per hour of flight (N/h, counted; V = %g ft/s) "
                    "at y = k sigma_gen in each channel's unit\n",
                    r.airspeed_fps);
      o << b;
      int name_w = 9;  // the longest channel name
      for (const ChannelResult& c : r.channels) name_w = std::max(name_w, int(c.model.name.size()));
      std::snprintf(b, sizeof b, "  %-*s %-6s", name_w, "channel", "unit");
      std::string head = b;
      for (double k : ks) {
        std::snprintf(b, sizeof b, " %9s %9s", ("y(" + std::to_string(int(k)) + " sig)").c_str(), "N/h");
        head += b;
      }
      o << head << "\n";
      for (const ChannelResult& c : r.channels) {
        std::snprintf(b, sizeof b, "  %-*s %-6s", name_w, c.model.name.c_str(), c.model.unit.c_str());
        std::string line = b;
        for (double k : ks) {
          const std::ptrdiff_t i = index_of(c, k);
          if (i < 0)
            std::snprintf(b, sizeof b, " %9s %9s", "-", "-");
          else {
            const double n_h = c.rate_up_per_ft[std::size_t(i)] * per_hour;
            std::snprintf(b, sizeof b, n_h >= 1e4 && n_h < 1e9 ? " %9.4g %9.0f" : " %9.4g %9.4g",
                          c.levels[std::size_t(i)], n_h);
          }
          line += b;
        }
        o << line << "\n";
      }
    }
  }
  {  // each warning once, for all the channels that carry the same text after their name
    std::vector<std::pair<std::string, std::string>> seen;  // text, channel names
    for (const ChannelResult& c : r.channels)
      for (const std::string& w : c.warnings) {
        const std::string text = w.substr(w.find(": ") + 2);
        auto it = std::find_if(seen.begin(), seen.end(), [&](const auto& e) { return e.first == text; });
        if (it == seen.end()) seen.emplace_back(text, c.model.name);
        else it->second += " " + c.model.name;
      }
    for (const auto& [text, names] : seen) o << "  warning (" << names << "): " << text << "\n";
  }
  if (!r.loads.empty() && r.loads_model) {
    const LoadsModel& lm = *r.loads_model;
    o << "loads: " << lm.description << "\n";
    std::snprintf(b, sizeof b,
                  "  PSD method (CS-25.341(b)) vs Monte Carlo [95 %% CI]; U_sigma = %g ft/s, design "
                  "rate %g per hour\n",
                  lm.u_sigma_fps, lm.design_rate_per_hour);
    o << b;
    for (const LoadComparison& l : r.loads) {
      const bool g = l.unit == "g";
      std::snprintf(b, sizeof b, "  %s [%s]:\n", l.output.c_str(), l.unit.c_str());
      o << b;
      std::snprintf(b, sizeof b, "    %-26s %12s %28s\n", "", "PSD", "Monte Carlo [95 % CI]");
      o << b;
      auto row = [&](const char* name, double psd, double mc, double lo, double hi) {
        std::snprintf(b, sizeof b, "    %-26s %12.5g %12.5g [%.5g, %.5g]\n", name, psd, mc, lo, hi);
        o << b;
      };
      row("sigma_y", l.psd_sigma, l.mc_sigma, l.mc_sigma_lo, l.mc_sigma_hi);
      row("A_bar (per ft/s)", l.psd_a_bar, l.mc_a_bar, l.mc_a_bar_lo, l.mc_a_bar_hi);
      row("N0, Rice (per s)", l.psd_n0_per_s, l.mc_n0_per_s, l.mc_n0_lo, l.mc_n0_hi);
      row("N0, sampled at dt (per s)", l.psd_n0_sampled_per_s, l.mc_n0_per_s, l.mc_n0_lo, l.mc_n0_hi);
      if (g) {
        row("limit load 1 g + U_s A_bar", 1 + l.psd_limit_increment, 1 + l.mc_limit_increment,
            1 + l.mc_limit_lo, 1 + l.mc_limit_hi);
        row("limit load 1 g - U_s A_bar", 1 - l.psd_limit_increment, 1 - l.mc_limit_increment,
            1 - l.mc_limit_hi, 1 - l.mc_limit_lo);
      } else {
        row("limit increment U_s A_bar", l.psd_limit_increment, l.mc_limit_increment,
            l.mc_limit_lo, l.mc_limit_hi);
      }
      row("level at design rate (Rice)", l.psd_design_level, l.mc_design_level, l.mc_design_lo,
          l.mc_design_hi);
    }
  }
  return o.str();
}

}  // namespace gustmc
