// The keys of `gustmc run` (one table: name, type, default, help) and RunSettings: keys as they
// arrive from TOML files and --set, checked by name and type.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <toml++/toml.h>

#include "config_reader.hpp"
#include "gustmc/error.hpp"
#include "gustmc/run_config.hpp"

namespace gustmc {
namespace {

using K = ConfigKind;

// The table of keys. The defaults make a loads-study ensemble: von Karman at 5,000 ft,
// 500 ft/s, moderate turbulence (probability of exceedance 1e-3), u v w p q r, 1,000
// realizations of 100,000 ft sampled every 4 ft (25,000 samples, 600 MB of float32). Dx = 4 ft
// keeps < 5 % of the q, r variance above the Nyquist frequency (their spectra fall as Omega^-5/3);
// the SoS band ends at half the Nyquist frequency (upper-bound tail policy).
const std::vector<ConfigKey> kKeys = {
    {"turbulence.model", K::string, "\"von-karman\"", "dryden | von-karman"},
    {"turbulence.spec", K::string, "\"mil-f-8785c\"",
     "mil-f-8785c | mil-hdbk-1797 (1797 writes lateral/vertical scales as half lengths)"},
    {"turbulence.vk_constant", K::string, "\"spec\"",
     "von Karman a/L: spec (1.339) | exact (1.3389853, integrates to sigma^2 exactly)"},
    {"turbulence.altitude_ft", K::number, "5000.0", "height above ground [ft], 0 ... 80,000"},
    {"turbulence.altitude_m", K::number, "", "height above ground [m] (instead of altitude_ft)"},
    {"turbulence.airspeed_fps", K::number, "500.0", "true airspeed V [ft/s], > 0"},
    {"turbulence.airspeed_mps", K::number, "", "true airspeed V [m/s] (instead of airspeed_fps)"},
    {"turbulence.wingspan_ft", K::number, "100.0", "wingspan b [ft] (p, q, r spectra), > 0"},
    {"turbulence.wingspan_m", K::number, "", "wingspan b [m] (instead of wingspan_ft)"},
    {"turbulence.probability", K::number, "1e-3",
     "probability of exceedance, MIL-F-8785C Fig. 7: 2e-1 1e-1 1e-2 1e-3 1e-4 1e-5 1e-6 "
     "(used when no sigma / w20 is given; 1e-3 = moderate)"},
    {"turbulence.sigma_fps", K::number, "", "sigma_w directly [ft/s], > 0"},
    {"turbulence.sigma_mps", K::number, "", "sigma_w directly [m/s], > 0"},
    {"turbulence.w20_kt", K::number, "", "wind speed at 20 ft [kt] (low-altitude intensity)"},

    {"generator.method", K::string, "\"sos-reinsch\"",
     "default sos-reinsch for von-karman, dryden-exact for dryden; "
     "sos-reinsch (Reinsch's recurrence, the fastest) | sos-rotation | sos-exact-simd | "
     "sos-exact-libm | sos-beal | ... | dryden-beal | dryden-exact | vk-rational (gustmc run "
     "--list-methods)"},
    {"generator.fraction", K::number, "0.01",
     "SoS power fraction per term f (Beal Eq. 9), 1/f an integer, 1e-6 ... 0.5"},
    {"generator.terms", K::integer, "0", "SoS terms K; 0 = from fraction"},
    {"generator.tail_policy", K::string, "\"upper-bound\"",
     "SoS top segment (Beal Eqs. 13-14): drop-last | upper-bound | psd-fraction"},
    {"generator.omega_max_rad_per_ft", K::number, "0.0",
     "upper bound of the split band [rad/ft] (tail_policy = upper-bound); 0 = pi / (2 Dx), "
     "half the Nyquist frequency"},
    {"generator.psd_fraction", K::number, "0.04",
     "cutoff Phi/Phi_max (tail_policy = psd-fraction), 0 ... 1"},
    {"generator.rescale", K::boolean, "false",
     "scale A so that the retained terms carry the full sigma^2"},
    {"generator.precision", K::string, "\"auto\"",
     "SoS arithmetic: auto (the kernel's own) | float32 | float64"},
    {"generator.tolerance_rad", K::number, "0.1",
     "sos-beal small-angle tolerance delta [rad] (Beal Eqs. 15-18), (0, pi]"},
    {"generator.anchor_interval", K::integer, "0",
     "SoS recurrences re-anchored every M samples: 0 = kernel default, else 2^j in [2, 256]"},
    {"generator.frequency_mode", K::string, "\"fixed\"",
     "SoS frequencies: fixed (segment centroids, the paper) | randomized (within each segment)"},
    {"generator.arch", K::string, "\"auto\"", "CPU kernel architecture: auto | avx512 | avx2 | sse2"},
    {"generator.backend", K::string, "\"cpu\"",
     "cpu | cuda (NVIDIA GPU; SoS exact-simd, exact-libm, rotation, reinsch and the Dryden "
     "filters) | auto (the GPU when one is present and the method is ported)"},
    {"generator.rate_method", K::string, "\"differences\"",
     "Dryden q, r: differences (Beal Eqs. 45-46) | filter (MIL-F-8785C H_q, H_r)"},
    {"generator.rate_signs", K::string, "\"+q-r\"", "q, r sign convention: +q-r | +q+r | -q+r"},
    {"generator.vertical_tail_arm_ft", K::number, "0.0",
     "c.g. to vertical tail [ft] (r by differences); 0 = unset"},
    {"generator.horizontal_tail_arm_ft", K::number, "0.0",
     "c.g. to horizontal tail or canard [ft] (q by differences); 0 = unset"},
    {"generator.canard", K::boolean, "false", "the pitch surface is a canard ahead of the c.g."},

    {"run.components", K::string_list, "[\"u\", \"v\", \"w\", \"p\", \"q\", \"r\"]",
     "gust components: u v w [ft/s], p q r [rad/s]"},
    {"run.dx_ft", K::number, "4.0", "sample spacing along the path Dx [ft], > 0"},
    {"run.dx_m", K::number, "", "sample spacing [m] (instead of dx_ft)"},
    {"run.dt_s", K::number, "", "time step [s]: Dx = V dt (instead of dx_ft)"},
    {"run.length_ft", K::number, "100000.0", "record length [ft]; samples = round(length / Dx)"},
    {"run.length_m", K::number, "", "record length [m] (instead of length_ft)"},
    {"run.duration_s", K::number, "", "record duration [s]: length = V duration"},
    {"run.realizations", K::integer, "1000", "number of realizations, >= 1"},
    {"run.first_realization", K::integer, "0",
     "index of the first realization (a sub-range of a larger ensemble)"},
    {"run.seed", K::integer, "1", "random seed, 0 ... 2^63-1"},
    {"run.block_realizations", K::integer, "0",
     "realizations per generated block; 0 = auto (whole HDF5 chunks)"},
    {"run.threads", K::integer, "0", "OpenMP threads; 0 = OMP_NUM_THREADS or all cores"},

    {"output.path", K::string, "\"gustmc_ensemble.h5\"", "HDF5 file written"},
    {"output.chunk_mib", K::number, "4.0", "target HDF5 chunk size [MiB], 0.0625 ... 1024"},
    {"output.compression", K::string, "\"none\"",
     "none | deflate (costly: gust samples are noise-like, ratio ~1.08)"},
    {"output.deflate_level", K::integer, "1", "deflate level 1 ... 9"},
    {"output.shuffle", K::boolean, "false", "byte shuffle before deflate"},
    {"output.fsync", K::boolean, "true", "fsync the file before renaming it into place"},
    {"output.store", K::string, "\"histories\"",
     "histories (every realization, plus /analysis) | statistics (only the in-situ /analysis "
     "results and the first output.keep_histories realizations)"},
    {"output.keep_histories", K::integer, "0",
     "store = statistics: realizations whose histories are kept, 0 ... run.realizations"},

    {"analysis.enabled", K::boolean, "true",
     "in-situ statistics, exceedance and loads analysis into /analysis (gustmc analyze does the "
     "same from a stored file)"},
    {"analysis.levels_sigma", K::number_list, "[0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0]",
     "exceedance levels in multiples of each channel's target sigma, each 0 ... 20"},
    {"analysis.welch_segment", K::integer, "0",
     "Welch PSD segment [samples], even, 8 ... samples (Hann window, 50 % overlap); 0 = 1024 or "
     "the longest power of two the record holds; -1 = no PSD"},
    {"analysis.max_lag", K::integer, "-1",
     "autocovariance lags [samples], 0 ... samples - 1; -1 = min(256, samples - 1)"},
    {"analysis.acov_realizations", K::integer, "16",
     "autocovariance from the first N realizations (it costs max_lag + 1 multiply-adds per "
     "sample); 0 = all"},
    {"analysis.psd_realizations", K::integer, "256",
     "Welch PSD from the first N realizations (its FFTs cost more than the generation of the "
     "fast kernels; 256 records of 25,000 samples already give 12,000 segments, a 1 % standard "
     "error per bin); 0 = all"},
    {"analysis.flight_length_ft", K::number, "0.0",
     "flight length for P(level exceeded in a flight) [ft]; 0 = the record length"},

    {"loads.model", K::string, "\"none\"",
     "linear response run over every realization: none | example-747 (rigid 747 in plunge and "
     "pitch, NASA CR-2144; the built-in job's) | state-space (loads.A ... D) | transfer-function"},
    {"loads.states", K::integer, "0", "state-space: number of states n, 1 ... 64"},
    {"loads.A", K::number_list, "", "state-space A (n x n, row-major) [1/s]"},
    {"loads.B", K::number_list, "", "state-space B (n x m, row-major; m = len(loads.inputs))"},
    {"loads.C", K::number_list, "", "state-space C (p x n, row-major; p = len(loads.outputs))"},
    {"loads.D", K::number_list, "", "state-space D (p x m, row-major); default zeros"},
    {"loads.numerator", K::number_list, "", "transfer-function numerator, highest power of s first"},
    {"loads.denominator", K::number_list, "", "transfer-function denominator, highest power first"},
    {"loads.inputs", K::string_list, "[\"w\"]", "gust inputs of the model, among run.components"},
    {"loads.outputs", K::string_list, "", "output names (state-space, transfer-function)"},
    {"loads.output_units", K::string_list, "", "output units, one per output"},
    {"loads.u_sigma_fps", K::number, "0.0",
     "design gust intensity U_sigma [ft/s TAS] of CS-25.341(b)(3); 0 = U_sigma,ref at V_C with "
     "F_g = 1 (90 ft/s at sea level, linear to 79 ft/s at 24,000 ft, constant above)"},
    {"loads.design_rate_per_hour", K::number, "2e-5",
     "exceedance rate of the design load [1/h], (0, N0)"},
    {"loads.skip_s", K::number, "-1.0",
     "transient left out of the response statistics [s]; < 0 = 5 / min |Re(eig A)|"},
    {"loads.store_histories", K::boolean, "true", "write the response histories (/loads/<name>)"},

    {"discrete_gust.directions", K::string_list, "[\"vertical\"]",
     "gustmc discrete-gust: vertical (the loads model's w inputs) | lateral (its v inputs)"},
    {"discrete_gust.gradients_ft", K::number_list, "",
     "gust gradients H swept [ft], each 30 ... 350 (CS-25.341(a)(3)); default: gradient_count "
     "values evenly spaced"},
    {"discrete_gust.gradient_count", K::integer, "20", "gradients in the default sweep, 2 ... 10000"},
    {"discrete_gust.refine", K::boolean, "true",
     "refine each output's critical H between its grid neighbours (golden section)"},
    {"discrete_gust.speed", K::string, "\"vb-vc\"",
     "reference gust velocity of CS-25.341(a)(5): vb-vc (between V_B and V_C) | vd (half)"},
    {"discrete_gust.u_ref_eas_fps", K::number, "0.0",
     "reference gust velocity U_ref [ft/s EAS]; 0 = CS-25.341(a)(5) at turbulence.altitude_ft"},
    {"discrete_gust.f_g", K::number, "0.0",
     "flight profile alleviation factor F_g, (0, 1]; 0 = CS-25.341(a)(6) from zmo_ft and the "
     "weights (1 is the conservative value)"},
    {"discrete_gust.zmo_ft", K::number, "", "maximum operating altitude Z_mo [ft] (CS-25.1527), for F_g"},
    {"discrete_gust.mlw_lb", K::number, "", "maximum landing weight MLW [lb], for F_g"},
    {"discrete_gust.mtow_lb", K::number, "", "maximum take-off weight MTOW [lb], for F_g"},
    {"discrete_gust.mzfw_lb", K::number, "", "maximum zero-fuel weight MZFW [lb], for F_g"},
    {"discrete_gust.dt_s", K::number, "0.0",
     "sample interval of the responses [s]; 0 = 1/100 of the gust, or 1/20 of the fastest mode's "
     "time constant"},
    {"discrete_gust.path", K::string, "\"gustmc_discrete_gust.h5\"",
     "HDF5 file of gustmc discrete-gust (format gustmc-discrete-gust)"},
};

const ConfigKey* find_key(std::string_view name) {
  for (const ConfigKey& k : kKeys)
    if (k.name == name) return &k;
  return nullptr;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string kind_name(ConfigKind k) {
  switch (k) {
    case K::boolean: return "a boolean";
    case K::integer: return "an integer";
    case K::number: return "a number";
    case K::string: return "a string";
    case K::string_list: return "a list of strings";
    case K::number_list: return "a list of numbers";
  }
  return "?";
}

std::string describe(const ConfigValue& v) {
  return std::visit(
      [](const auto& x) -> std::string {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, bool>) return x ? "true" : "false";
        else if constexpr (std::is_same_v<T, std::int64_t>) return std::to_string(x);
        else if constexpr (std::is_same_v<T, double>) return format_number(x);
        else if constexpr (std::is_same_v<T, std::string>) return "'" + x + "'";
        else if constexpr (std::is_same_v<T, std::vector<double>>) {
          std::string s = "[";
          for (std::size_t i = 0; i < x.size(); ++i) s += (i ? ", " : "") + format_number(x[i]);
          return s + "]";
        } else {
          std::string s = "[";
          for (std::size_t i = 0; i < x.size(); ++i) s += (i ? ", '" : "'") + x[i] + "'";
          return s + "]";
        }
      },
      v);
}

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream is(s);
  while (std::getline(is, item, ',')) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

/// Brings `v` to the key's kind (integers are numbers; integral numbers are integers).
ConfigValue coerce(const ConfigKey& key, ConfigValue v) {
  auto bad = [&] {
    return Error(Errc::invalid_input, key.name,
                 "expected " + kind_name(key.kind) + ", got " + describe(v));
  };
  switch (key.kind) {
    case K::boolean:
      if (std::holds_alternative<bool>(v)) return v;
      if (auto* i = std::get_if<std::int64_t>(&v); i && (*i == 0 || *i == 1)) return *i == 1;
      if (auto* s = std::get_if<std::string>(&v)) {
        if (*s == "true") return true;
        if (*s == "false") return false;
      }
      throw bad();
    case K::integer:
      if (std::holds_alternative<std::int64_t>(v)) return v;
      if (auto* d = std::get_if<double>(&v);
          d && std::isfinite(*d) && std::trunc(*d) == *d && std::fabs(*d) < 9.2e18)
        return static_cast<std::int64_t>(*d);
      throw bad();
    case K::number:
      if (auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
      if (std::holds_alternative<double>(v)) return v;
      throw bad();
    case K::string:
      if (std::holds_alternative<std::string>(v)) return v;
      throw bad();
    case K::string_list:
      if (std::holds_alternative<std::vector<std::string>>(v)) return v;
      if (auto* s = std::get_if<std::string>(&v)) return split_list(*s);
      if (auto* d = std::get_if<std::vector<double>>(&v); d && d->empty())
        return std::vector<std::string>{};
      throw bad();
    case K::number_list:
      if (std::holds_alternative<std::vector<double>>(v)) return v;
      if (auto* l = std::get_if<std::vector<std::string>>(&v); l && l->empty())
        return std::vector<double>{};
      if (auto* d = std::get_if<double>(&v)) return std::vector<double>{*d};
      if (auto* i = std::get_if<std::int64_t>(&v)) return std::vector<double>{double(*i)};
      throw bad();
  }
  throw bad();
}

ConfigValue from_node(const toml::node& n, const std::string& key) {
  if (auto b = n.value_exact<bool>()) return *b;
  if (n.is_integer()) return *n.value_exact<std::int64_t>();
  if (n.is_floating_point()) return *n.value_exact<double>();
  if (auto s = n.value_exact<std::string>()) return *s;
  if (const toml::array* a = n.as_array()) {
    // A list of strings, or of numbers (matrices are written flat, row-major).
    if (!a->empty() && (a->front().is_integer() || a->front().is_floating_point())) {
      std::vector<double> numbers;
      for (const toml::node& e : *a) {
        auto d = e.value<double>();
        if (!d || !(e.is_integer() || e.is_floating_point()))
          throw Error(Errc::invalid_input, key, "expected a list of numbers");
        numbers.push_back(*d);
      }
      return numbers;
    }
    std::vector<std::string> items;
    for (const toml::node& e : *a) {
      auto s = e.value_exact<std::string>();
      if (!s) throw Error(Errc::invalid_input, key, "expected a list of strings or of numbers");
      items.push_back(*s);
    }
    return items;
  }
  throw Error(Errc::invalid_input, key, "unsupported TOML value (dates and inline tables are not keys)");
}

void merge_table(RunSettings& s, const toml::table& t, const std::string& prefix) {
  for (auto&& [k, node] : t) {
    const std::string name = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const toml::table* sub = node.as_table()) {
      // A table that is itself a key's name would be a type error; anything else recurses.
      if (find_key(name)) throw Error(Errc::invalid_input, name, "expected a value, got a table");
      bool section = false;
      for (const ConfigKey& key : kKeys) section |= key.name.rfind(name + ".", 0) == 0;
      if (!section)
        throw Error(Errc::invalid_input, name,
                    "unknown section (did you mean '" + nearest_config_key(name) + "'?)");
      merge_table(s, *sub, name);
    } else {
      s.set(name, from_node(node, name));
    }
  }
}

}  // namespace

const ConfigKey* find_config_key(std::string_view name) { return find_key(name); }

const ConfigValue& default_config_value(const ConfigKey& key) {
  static const std::map<std::string, ConfigValue, std::less<>> defaults = [] {
    std::map<std::string, ConfigValue, std::less<>> d;
    for (const ConfigKey& k : kKeys) {
      if (k.default_toml.empty()) continue;
      toml::table t = toml::parse("v = " + k.default_toml);
      d.emplace(k.name, coerce(k, from_node(*t.get("v"), k.name)));
    }
    return d;
  }();
  return defaults.at(key.name);
}

const std::vector<ConfigKey>& run_config_keys() { return kKeys; }

std::string nearest_config_key(std::string_view key) {
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const ConfigKey& k : kKeys) {
    std::size_t d = edit_distance(key, k.name);
    // "realizations" should find "run.realizations": also compare the leaf when no section given.
    if (key.find('.') == std::string_view::npos)
      d = std::min(d, edit_distance(key, std::string_view(k.name).substr(k.name.find('.') + 1)));
    if (d < best_d) best_d = d, best = k.name;
  }
  return best;
}

void RunSettings::set(std::string_view key, ConfigValue value) {
  const ConfigKey* k = find_key(key);
  if (!k)
    throw Error(Errc::invalid_input, std::string(key),
                "unknown key (did you mean '" + nearest_config_key(key) + "'?)");
  values_.insert_or_assign(std::string(key), coerce(*k, std::move(value)));
}

namespace {

/// One TOML value, or nullopt where `text` is not one (a bare word such as sos-beal or out.h5).
std::optional<ConfigValue> toml_value(const std::string& text, const std::string& key) {
  try {
    toml::table t = toml::parse("v = " + text);
    if (const toml::node* n = t.get("v")) return from_node(*n, key);
  } catch (const toml::parse_error&) {
  }
  return std::nullopt;
}

/// A --set value read by the key's kind: a TOML value where the text is one; otherwise bare
/// words, and for a list key the items of "a,b" or "[a, b]", each a TOML value or a bare word.
ConfigValue assignment_value(const ConfigKey& k, std::string text) {
  const bool quoted = !text.empty() && (text.front() == '"' || text.front() == '\'');
  if (k.kind == K::string) {
    if (!quoted) return text;  // a path or a name: taken as written
    if (auto v = toml_value(text, k.name)) return *v;
    throw Error(Errc::invalid_input, k.name, "unterminated string " + text);
  }
  if (auto v = toml_value(text, k.name)) return *v;
  if (k.kind != K::string_list && k.kind != K::number_list) return text;  // coerce names the type
  if (text.size() >= 2 && text.front() == '[' && text.back() == ']') text = text.substr(1, text.size() - 2);
  std::vector<std::string> words;
  std::vector<double> numbers;
  for (const std::string& item : split_list(text)) {
    const std::optional<ConfigValue> v = toml_value(item, k.name);
    if (k.kind == K::string_list) {
      const std::string* s = v ? std::get_if<std::string>(&*v) : nullptr;
      words.push_back(s ? *s : item);
    } else {
      const double* d = v ? std::get_if<double>(&*v) : nullptr;
      const std::int64_t* i = v ? std::get_if<std::int64_t>(&*v) : nullptr;
      if (!d && !i) throw Error(Errc::invalid_input, k.name, "expected a list of numbers, got '" + item + "'");
      numbers.push_back(d ? *d : static_cast<double>(*i));
    }
  }
  if (k.kind == K::string_list) return words;
  return numbers;
}

}  // namespace

void RunSettings::set_assignment(std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw Error(Errc::invalid_input, "--set",
                "'" + std::string(assignment) + "' is not of the form key=value");
  std::string key(assignment.substr(0, eq)), text(assignment.substr(eq + 1));
  key.erase(key.find_last_not_of(" \t") + 1);
  key.erase(0, key.find_first_not_of(" \t"));
  text.erase(text.find_last_not_of(" \t") + 1);
  text.erase(0, text.find_first_not_of(" \t"));
  const ConfigKey* k = find_key(key);
  if (!k)
    throw Error(Errc::invalid_input, key, "unknown key (did you mean '" + nearest_config_key(key) + "'?)");
  set(key, assignment_value(*k, text));
}

void RunSettings::merge_toml(std::string_view text, std::string_view source) {
  toml::table t;
  try {
    t = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << e.description() << " (line " << e.source().begin.line << ", column "
        << e.source().begin.column << ")";
    throw Error(Errc::invalid_input, std::string(source), msg.str());
  }
  merge_table(*this, t, "");
}

void RunSettings::merge_toml_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw Error(Errc::io, path.string(), "cannot read the configuration file");
  std::stringstream ss;
  ss << in.rdbuf();
  merge_toml(ss.str(), path.string());
}

namespace {
/// The keys the built-in job sets beyond their defaults, as TOML values.
const std::vector<std::pair<std::string, std::string>> kBuiltinJob = {
    {"loads.model", "\"example-747\""},
};
}  // namespace

RunSettings builtin_job_settings() {
  RunSettings s;
  for (const auto& [key, toml_text] : kBuiltinJob) {
    toml::table t = toml::parse("v = " + toml_text);
    s.set(key, from_node(*t.get("v"), key));
  }
  return s;
}

std::string default_run_config_toml() {
  std::string out =
      "# gustmc run configuration (the built-in job; edit and pass as `gustmc run FILE`).\n"
      "# Any key can be overridden with --set key=value. Commented keys are optional\n"
      "# alternatives (metric units, other intensity inputs).\n";
  std::string section;
  for (const ConfigKey& k : kKeys) {
    const std::string sec = k.name.substr(0, k.name.find('.'));
    const std::string leaf = k.name.substr(k.name.find('.') + 1);
    if (sec != section) {
      out += "\n[" + sec + "]\n";
      section = sec;
    }
    out += "# " + k.help + "\n";
    const auto job = std::find_if(kBuiltinJob.begin(), kBuiltinJob.end(),
                                  [&](const auto& e) { return e.first == k.name; });
    if (job != kBuiltinJob.end())
      out += leaf + " = " + job->second + "  # the built-in job's; the key's default is " +
             k.default_toml + "\n";
    else if (k.default_toml.empty())
      out += "# " + leaf + " = \n";
    else
      out += leaf + " = " + k.default_toml + "\n";
  }
  return out;
}


}  // namespace gustmc
