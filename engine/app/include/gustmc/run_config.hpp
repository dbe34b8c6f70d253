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

#include "gustmc/angular_rates.hpp"
#include "gustmc/component.hpp"
#include "gustmc/cpu_arch.hpp"
#include "gustmc/discrete_gust.hpp"
#include "gustmc/ensemble_analysis.hpp"
#include "gustmc/ensemble_file.hpp"
#include "gustmc/equal_power_segmentation.hpp"
#include "gustmc/generator.hpp"
#include "gustmc/loads_model.hpp"
#include "gustmc/method.hpp"
#include "gustmc/mil_spec.hpp"
#include "gustmc/name_table.hpp"
#include "gustmc/sample_grid.hpp"
#include "gustmc/sos_plan.hpp"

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

/// The built-in job (what `gustmc run` without a file runs): every key's default, and the keys it
/// sets beyond them (loads.model = "example-747": the example 747's loads study).
RunSettings builtin_job_settings();

/// The built-in job as a commented TOML file (`gustmc run --print-default`).
std::string default_run_config_toml();

/// generator.backend: where the generator runs.
enum class Backend {
  cpu,
  cuda,       ///< the registered DeviceBackend (gustmc::cuda), else an error naming the key
  automatic,  ///< the device when one is registered and present and the method is ported, else the CPU
};
inline constexpr NameTable<Backend, 3> backend_names{
    {{Backend::cpu, "cpu"}, {Backend::cuda, "cuda"}, {Backend::automatic, "auto"}}};
/// generator.precision: "auto" (the kernel's own), "float32", "float64".
inline constexpr NameTable<std::optional<SosPrecision>, 3> config_precision_names{
    {{std::nullopt, "auto"}, {SosPrecision::float32, "float32"}, {SosPrecision::float64, "float64"}}};
/// generator.arch: "auto" (default_cpu_arch()), or one arch.
inline constexpr NameTable<std::optional<CpuArch>, 4> config_arch_names{{{std::nullopt, "auto"},
                                                                         {CpuArch::avx512, "avx512"},
                                                                         {CpuArch::avx2, "avx2"},
                                                                         {CpuArch::sse2, "sse2"}}};

/// Parameters of the generator plans. Which apply depends on `method` (method.hpp).
struct GeneratorSettings {
  Method method = Method::sos_reinsch;
  double fraction = 0.01;            ///< SoS power fraction per term f (Beal Eq. 9); 1/f integer
  std::int64_t terms = 0;            ///< SoS term count K; 0 = from fraction (K = 1/f - drop)
  TailPolicy tail = TailPolicy::upper_bound;
  double omega_max_rad_per_ft = 0;   ///< upper-bound band edge (rad/ft); resolved 0 -> pi/(2 Dx)
  double psd_fraction = 0.04;        ///< psd-fraction tail policy: cutoff Phi / Phi_max
  bool rescale = false;              ///< scale A so the retained terms carry the full sigma^2
  std::optional<SosPrecision> precision;  ///< SoS arithmetic; nullopt: the kernel's own
  double tolerance_rad = 0.1;        ///< sos-beal small-angle tolerance delta [rad] (Beal Eq. 18)
  std::int64_t anchor_interval = 0;  ///< SoS recurrence re-anchoring every M samples; 0 = default
  FrequencyMode frequency_mode = FrequencyMode::fixed;  ///< SoS: centroids (the paper) or randomized
  std::optional<CpuArch> arch;       ///< CPU kernel arch; nullopt: default_cpu_arch()
  Backend backend = Backend::cpu;
  RateMethod rate_method = RateMethod::differences;  ///< Dryden q, r (Eqs. 45-46 or the spec filters)
  RateSigns rate_signs = RateSigns::plus_q_minus_r;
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
inline constexpr NameTable<OutputSettings::Store, 2> store_names{
    {{OutputSettings::Store::histories, "histories"}, {OutputSettings::Store::statistics, "statistics"}}};

/// A resolved, validated run: what the engine needs, with every unit explicit.
struct RunConfig {
  TurbulenceInput turbulence;
  TurbulenceParameters parameters;   ///< MIL-F-8785C sigma, L evaluated from `turbulence`
  GeneratorSettings generator;
  std::vector<Component> components;
  SampleGrid grid;                   ///< Dx (run.dx_ft) and samples = round(length / Dx)
  double length_ft = 0;              ///< record length as given (run.length_ft)
  std::int64_t realizations = 1000;
  std::uint64_t first_realization = 0;
  std::uint64_t seed = 1;
  std::int64_t block_realizations = 0;  ///< 0 = auto (whole chunks, a few tens of MiB)
  int threads = 0;                   ///< 0 = OpenMP default
  OutputSettings output;
  AnalysisSettings analysis;
  LoadsSettings loads;
  DiscreteGustSettings discrete_gust;     ///< gustmc discrete-gust (the [discrete_gust] keys)
  std::string discrete_gust_path = "gustmc_discrete_gust.h5";
  /// Every explicitly given or defaulted key with its value, for provenance attributes.
  std::vector<Attribute> inputs;
};

/// Validates `settings` (defaults filled in) and evaluates the spec point. Throws Error naming
/// the key at fault: unknown value, out-of-range number, conflicting metric/imperial keys.
RunConfig resolve_run_config(const RunSettings& settings);

/// "A:B" -> first = A, count = B - A (0 <= A < B < 2^48).
std::pair<std::uint64_t, std::int64_t> parse_realization_range(std::string_view range);

}  // namespace gustmc
