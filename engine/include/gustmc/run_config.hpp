// Configuration of an ensemble run (`gustmc run`): a flat set of dotted keys ("run.realizations")
// read from TOML, overridden by `--set key=value`, then resolved into a validated RunConfig.
//
// Every key has one type and one documented default; a key that is not in the table is an error
// that names the nearest valid key (edit distance), as pbrt's ReportUnused does for scene files.
// Unit-suffixed keys have metric twins (altitude_ft / altitude_m, ...); giving both is an error.
#pragma once
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "gustmc/component.hpp"
#include "gustmc/equal_power_segmentation.hpp"
#include "gustmc/generator.hpp"
#include "gustmc/mil_spec.hpp"

namespace gustmc {

/// A configuration value as written in TOML (integers and floats are kept apart so that
/// `run.realizations = 1.5` is rejected instead of truncated).
using ConfigValue = std::variant<bool, std::int64_t, double, std::string, std::vector<std::string>,
                                 std::vector<double>>;

enum class ConfigKind { boolean, integer, number, string, string_list, number_list };

struct ConfigKey {
  std::string name;           ///< "section.key"
  ConfigKind kind;
  std::string default_toml;   ///< the default as TOML text; empty = no default (optional key)
  std::string help;           ///< one line, with the unit and the allowed range
};

/// All keys of `gustmc run`, in the order --print-default writes them.
const std::vector<ConfigKey>& run_config_keys();

/// The keys explicitly given (file, then --set), validated by name and type as they arrive.
class RunSettings {
 public:
  /// Throws Error(invalid_input, key, "unknown key (did you mean '<nearest>'?)") or a type error.
  void set(std::string_view key, ConfigValue value);
  /// "key=value": value parsed as a TOML value; a bare word is a string and "a,b" a string list.
  void set_assignment(std::string_view assignment);
  /// Merges a TOML document (nested tables or dotted keys); `source` names it in messages.
  void merge_toml(std::string_view text, std::string_view source);
  void merge_toml_file(const std::filesystem::path& path);

  const std::map<std::string, ConfigValue, std::less<>>& values() const noexcept { return values_; }
  bool has(std::string_view key) const { return values_.find(key) != values_.end(); }

 private:
  std::map<std::string, ConfigValue, std::less<>> values_;
};

/// The nearest valid key to `key` by Levenshtein distance (for "did you mean").
std::string nearest_config_key(std::string_view key);

/// The built-in default as a commented TOML file (`gustmc run --print-default`).
std::string default_run_config_toml();

enum class Compression { none, deflate };

/// Parameters of the generator plans. Which apply depends on `method` (see ensemble_config.hpp).
struct GeneratorSettings {
  std::string method = "sos-reinsch";
  double fraction = 0.01;            ///< SoS power fraction per term f (Beal Eq. 9); 1/f integer
  std::int64_t terms = 0;            ///< SoS term count K; 0 = from fraction (K = 1/f - drop)
  TailPolicy tail = TailPolicy::upper_bound;
  double omega_max_rad_per_ft = 0;   ///< upper-bound band edge (rad/ft); resolved 0 -> pi/(2 Dx)
  double psd_fraction = 0.04;        ///< psd-fraction tail policy: cutoff Phi / Phi_max
  bool rescale = false;              ///< scale A so the retained terms carry the full sigma^2
  std::string precision = "auto";    ///< SoS arithmetic: auto (the kernel's own) | float32 | float64
  double tolerance_rad = 0.1;        ///< sos-beal small-angle tolerance delta [rad] (Beal Eq. 18)
  std::int64_t anchor_interval = 0;  ///< SoS recurrence re-anchoring every M samples; 0 = default
  std::string frequency_mode = "fixed";  ///< SoS: fixed (centroids, the paper) | randomized
  std::string arch = "auto";         ///< CPU kernel arch: auto | avx512 | avx2 | sse2
  std::string backend = "cpu";       ///< cpu | cuda | auto (the GPU when present and ported)
  std::string rate_method = "differences";  ///< Dryden q, r: differences (Eqs. 45-46) | filter
  std::string rate_signs = "+q-r";   ///< q, r sign convention: +q-r | +q+r | -q+r
  double vertical_tail_arm_ft = 0;   ///< c.g. to vertical tail (r by differences); 0 = unset
  double horizontal_tail_arm_ft = 0; ///< c.g. to horizontal tail / canard (q); 0 = unset
  bool canard = false;               ///< the pitch surface is a canard ahead of the c.g.
};

struct OutputSettings {
  std::string path = "gustmc_ensemble.h5";
  double chunk_mib = 4;              ///< target HDF5 chunk size (MiB)
  Compression compression = Compression::none;
  int deflate_level = 1;
  bool shuffle = false;
  bool fsync = true;                 ///< fsync the file and its directory before the rename
  bool force = false;                ///< overwrite an existing output (--force)
  /// histories: every realization's samples (plus /analysis when enabled); statistics: only the
  /// in-situ /analysis results and the first `keep_histories` realizations.
  enum class Store { histories, statistics } store = Store::histories;
  std::int64_t keep_histories = 0;
};

/// In-situ / post-hoc analysis (ensemble_analysis.hpp).
struct AnalysisSettings {
  bool enabled = true;
  /// Exceedance levels in multiples of each channel's target sigma.
  std::vector<double> levels_sigma{0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0};
  std::int64_t welch_segment = 1024;  ///< samples per Welch segment (Hann, 50 % overlap); 0 = no PSD
  std::int64_t max_lag = 256;         ///< autocovariance lags [samples]
  std::int64_t acov_realizations = 16;  ///< autocovariance from the first N realizations; 0 = all
  std::int64_t psd_realizations = 256;  ///< Welch PSD from the first N realizations; 0 = all
  double flight_length_ft = 0;        ///< exceedance-within-a-flight length; 0 = the record length
};

/// The linear aircraft response run over every realization (loads_model.hpp).
struct LoadsSettings {
  std::string model = "none";         ///< none | example-747 | state-space | transfer-function
  bool model_given = false;           ///< set explicitly (else the default, off where it cannot run)
  std::int64_t states = 0;            ///< state-space: n
  std::vector<double> A, B, C, D;     ///< state-space, row-major, time in s
  std::vector<double> numerator, denominator;  ///< transfer-function, highest power first
  std::vector<std::string> inputs{"w"};        ///< gust components driving the model
  std::vector<std::string> outputs;            ///< output names (state-space / TF)
  std::vector<std::string> output_units;
  double u_sigma_fps = 0;             ///< CS-25.341(b)(3) U_sigma; 0 = from altitude
  double design_rate_per_hour = 2e-5; ///< the exceedance rate of the design load
  double skip_s = -1;                 ///< transient left out of the statistics; < 0 = 5 / min|Re lambda|
  bool store_histories = true;        ///< write the output histories beside the gusts
};
/// A resolved, validated run: what the engine needs, with every unit explicit.
struct RunConfig {
  TurbulenceInput turbulence;
  TurbulenceParameters parameters;   ///< MIL-F-8785C sigma, L evaluated from `turbulence`
  GeneratorSettings generator;
  std::vector<Component> components;
  double dx_ft = 4;                  ///< sample spacing along the flight path
  double length_ft = 100000;         ///< record length; samples = round(length / dx)
  std::int64_t samples = 25000;
  std::int64_t realizations = 1000;
  std::uint64_t first_realization = 0;
  std::uint64_t seed = 1;
  std::int64_t block_realizations = 0;  ///< 0 = auto (whole chunks, a few tens of MiB)
  int threads = 0;                   ///< 0 = OpenMP default
  OutputSettings output;
  AnalysisSettings analysis;
  LoadsSettings loads;
  /// Every explicitly given or defaulted key with its value, for provenance attributes.
  std::vector<Attribute> inputs;
};

/// Validates `settings` (defaults filled in) and evaluates the spec point. Throws Error naming
/// the key at fault: unknown value, out-of-range number, conflicting metric/imperial keys.
RunConfig resolve_run_config(const RunSettings& settings);

/// "A:B" -> first = A, count = B - A (0 <= A < B < 2^48).
std::pair<std::uint64_t, std::int64_t> parse_realization_range(std::string_view range);

}  // namespace gustmc
