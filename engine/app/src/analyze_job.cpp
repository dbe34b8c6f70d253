// The `gustmc analyze` job: the configuration recorded in a stored file, the generator it describes
// (rebuilt on the CPU: the analysis compares the data with the process that generator makes), and
// the file's blocks through the same EnsembleAnalysis as the in-situ run.
#include "gustmc/analyze_job.hpp"

#include <algorithm>
#include <memory>

#include "gustmc/analysis_file.hpp"
#include "gustmc/ensemble_analysis.hpp"
#include "gustmc/ensemble_buffer.hpp"
#include "gustmc/ensemble_file.hpp"
#include "gustmc/error.hpp"
#include "gustmc/generator_factory.hpp"

namespace gustmc {
namespace {

/// The run's keys from the file's root attributes, then the analysis.* / loads.* overrides.
RunSettings recorded_settings(const std::vector<Attribute>& root, const std::vector<std::string>& overrides,
                              std::string& store) {
  RunSettings settings;
  store = "histories";
  bool auto_loads = false;
  for (const Attribute& a : root) {
    if (a.name.find('.') == std::string::npos) continue;
    const bool known = std::any_of(run_config_keys().begin(), run_config_keys().end(),
                                   [&](const ConfigKey& k) { return k.name == a.name; });
    if (!known) continue;
    std::visit([&](const auto& v) { settings.set(a.name, ConfigValue(v)); }, a.value);
    // Files written before loads.model = "auto" was retired record the rule it stood for: the
    // example 747 where w came from a spectrum.
    const std::string* text = std::get_if<std::string>(&a.value);
    if (a.name == "loads.model" && text && *text == "auto") auto_loads = true;
    if (a.name == "output.store") {
      if (!text) throw Error(Errc::hdf5, "output.store", "the file's attribute is not a string");
      store = *text;
    }
  }
  if (auto_loads) {
    const auto components = std::find_if(root.begin(), root.end(), [](const Attribute& a) { return a.name == "run.components"; });
    const auto method = std::find_if(root.begin(), root.end(), [](const Attribute& a) { return a.name == "generator.method"; });
    const std::string* listed = components != root.end() ? std::get_if<std::string>(&components->value) : nullptr;
    const std::string* name = method != root.end() ? std::get_if<std::string>(&method->value) : nullptr;
    const bool has_w = listed && listed->find('w') != std::string::npos;
    const bool pattern = name && *name == "test-pattern";
    settings.set("loads.model", std::string(has_w && !pattern ? "example-747" : "none"));
  }
  for (const std::string& s : overrides) {
    if (s.rfind("analysis.", 0) != 0 && s.rfind("loads.", 0) != 0)
      throw Error(Errc::invalid_input, "--set",
                  "'" + s + "': gustmc analyze takes analysis.* and loads.* keys only");
    settings.set_assignment(s);
  }
  settings.set("analysis.enabled", true);
  return settings;
}

}  // namespace

FileAnalysis analyze_ensemble(const std::string& path, const AnalyzeOptions& options) {
  const std::vector<std::string>& overrides = options.overrides;
  const std::int64_t block_realizations = options.block_realizations;
  const auto& progress = options.progress;
  check_ensemble_file(path);  // format and version
  if (options.in_place || !options.output.empty())  // before the work, not after it
    check_analysis_target(path, {options.output, options.in_place, options.force});
  auto file = std::make_unique<EnsembleFileReader>(path);
  FileAnalysis out;
  std::string store;
  out.config = resolve_run_config(recorded_settings(file->root_attributes(), overrides, store));
  RunConfig& config = out.config;
  if (store == "statistics")
    throw Error(Errc::invalid_input, path,
                "holds in-situ statistics only (output.store = statistics): its /analysis is "
                "already the analysis of the whole ensemble");
  const std::vector<Component> components = file->components();
  const std::int64_t rows = file->rows(), samples = file->samples();
  if (components.empty() || rows <= 0 || samples != config.grid.samples)
    throw Error(Errc::hdf5, path, "attributes components / realizations / samples missing or inconsistent");
  config.components = components;

  const EnsembleDescription ensemble = make_cpu_generator(config)->description();
  EnsembleAnalysis analysis(ensemble, config.analysis, make_loads_model(config.loads, ensemble));
  const std::int64_t row_bytes = samples * std::int64_t(components.size()) * 4;
  std::int64_t block = block_realizations > 0
                           ? block_realizations
                           : std::max<std::int64_t>(16, (std::int64_t{32} << 20) / row_bytes);
  block = std::min(block, rows);
  EnsembleBuffer buffer(components, samples, block, 16);
  for (Component c : components)  // the padding lanes are read (and ignored) by the statistics
    std::fill_n(buffer.view()[c], std::size_t(samples * buffer.view().ld), 0.0f);
  for (std::int64_t r0 = 0; r0 < rows; r0 += block) {
    BatchView<float> v = buffer.view();
    v.n_realizations = std::min(block, rows - r0);
    file->read_block(r0, v);
    analysis.write_block(r0, v.n_realizations, v);
    if (progress) progress(r0 + v.n_realizations, rows);
  }
  file.reset();  // closed before the file is opened for writing
  out.results = analysis.results();
  if (options.in_place || !options.output.empty()) {
    // The root's analysis.* / loads.* inputs become those of the analysis written.
    std::vector<Attribute> root;
    for (const Attribute& a : config.inputs)
      if (a.name.rfind("analysis.", 0) == 0 || a.name.rfind("loads.", 0) == 0) root.push_back(a);
    std::vector<std::string> remove;
    for (const ConfigKey& k : run_config_keys())
      if (k.name.rfind("analysis.", 0) == 0 || k.name.rfind("loads.", 0) == 0) remove.push_back(k.name);
    write_analysis_file(path, {options.output, options.in_place, options.force}, out.results,
                        "gustmc analyze", root, remove);
  }
  return out;
}

FileAnalysis analyze_ensemble_file(const std::string& path, const std::vector<std::string>& overrides,
                                   std::int64_t block_realizations,
                                   const std::function<void(std::int64_t, std::int64_t)>& progress) {
  AnalyzeOptions o;
  o.overrides = overrides;
  o.block_realizations = block_realizations;
  o.in_place = true;
  o.progress = progress;
  return analyze_ensemble(path, o);
}

}  // namespace gustmc
