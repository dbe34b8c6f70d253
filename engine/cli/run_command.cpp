// `gustmc run [CONFIG]`: an ensemble of gust histories streamed to one HDF5 file.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "gustmc/error.hpp"
#include "gustmc/generator_factory.hpp"
#include "gustmc/interrupt.hpp"
#include "gustmc/method.hpp"
#include "gustmc/progress.hpp"
#include "gustmc/run_config.hpp"
#include "gustmc/run_job.hpp"

namespace gustmc::cli {
namespace {

struct RunArgs {
  std::string config_file;
  std::vector<std::string> sets;
  std::string range;
  std::string output;
  std::string backend;
  bool quiet = false, force = false;
  ListingFlags listings;
  CLI::Option* output_option = nullptr;
};

/// The file, --set, -o, --backend and --realizations, in that order of precedence.
RunConfig config_from_arguments(const RunArgs& a) {
  // Without a file, the built-in job; a file starts from the keys' own defaults.
  RunSettings settings = a.config_file.empty() ? builtin_job_settings() : RunSettings{};
  if (!a.config_file.empty()) settings.merge_toml_file(a.config_file);
  for (const std::string& s : a.sets) settings.set_assignment(s);
  if (a.output_option->count() > 0) settings.set("output.path", a.output);  // "" is refused
  if (!a.backend.empty()) settings.set("generator.backend", a.backend);
  if (!a.range.empty()) {
    const auto [first, count] = parse_realization_range(a.range);
    settings.set("run.first_realization", static_cast<std::int64_t>(first));
    settings.set("run.realizations", count);
  }
  RunConfig config = resolve_run_config(settings);
  config.output.force = a.force;
  return config;
}

void print_header(const RunConfig& config, const EnsembleGenerator& generator, const RunEstimate& e) {
  std::fprintf(stderr,
               "gustmc run: %s %s, h = %g ft, V = %g ft/s, %s (%s); %lld realizations "
               "[%llu, %llu) x %lld samples (Dx = %g ft) of %zu components -> %s (%.4g MB, %lld "
               "rows stored)\n",
               std::string(model_name(config.parameters.model)).c_str(),
               std::string(spec_name(config.parameters.spec)).c_str(),
               config.parameters.altitude_ft, config.parameters.airspeed_fps,
               std::string(method_name(generator.method())).c_str(), generator.backend().c_str(),
               static_cast<long long>(config.realizations),
               static_cast<unsigned long long>(config.first_realization),
               static_cast<unsigned long long>(config.first_realization + config.realizations),
               static_cast<long long>(generator.samples()), generator.dx_ft(),
               config.components.size(), config.output.path.c_str(), e.file_bytes / 1e6,
               static_cast<long long>(e.stored_realizations));
  // The work, so that a long run (many terms, long records) shows as one before it starts.
  std::fprintf(stderr, "  work: %.3g samples", e.samples);
  if (e.term_samples > 0) std::fprintf(stderr, ", %.3g term-samples", e.term_samples);
  std::fprintf(stderr, "; buffers %.4g MB (blocks of %lld, %d threads)\n", e.memory_bytes / 1e6,
               static_cast<long long>(e.block_realizations), e.threads);
}

void print_summary(const RunConfig& config, const EnsembleGenerator& generator, const RunSummary& summary) {
  const EnsembleWriteSummary& s = summary.write;
  const double gb = static_cast<double>(s.file_bytes) / 1e9;
  std::string comps;
  for (const auto& m : s.stats.moments) comps += std::string(component_name(m.component));
  std::printf("wrote %s: %lld realizations x %lld samples of %s (%.3f GB; chunks %lld x %lld, "
              "blocks of %lld)\n",
              s.path.c_str(), static_cast<long long>(s.stats.realizations),
              static_cast<long long>(generator.samples()), comps.c_str(), gb,
              static_cast<long long>(s.chunk_rows), static_cast<long long>(s.chunk_columns),
              static_cast<long long>(s.stats.block_realizations));
  if (config.output.store == OutputSettings::Store::statistics)
    std::printf("  output.store = statistics: /analysis of all %lld realizations, histories of the "
                "first %lld kept\n",
                static_cast<long long>(s.stats.realizations),
                static_cast<long long>(config.output.keep_histories));
  if (!summary.analysis) std::printf("  %-4s %14s %14s %9s  %s\n", "comp", "sigma_hat", "sigma_target", "ratio", "unit");
  for (std::size_t i = 0; i < s.stats.moments.size() && !summary.analysis; ++i) {
    const ComponentMoments& m = s.stats.moments[i];
    std::printf("  %-4s %14.6g %14.6g %9.5f  %s\n", std::string(component_name(m.component)).c_str(),
                m.rms(), s.sigma_target[i], m.rms() / s.sigma_target[i],
                std::string(component_unit(m.component)).c_str());
  }
  std::printf("  wall %.2f s (generate %.2f s on the main thread, write %.2f s on the writer "
              "thread): %.1f realizations/s, %.1f MB/s\n",
              s.stats.wall_s, s.stats.generate_s, s.stats.write_s,
              static_cast<double>(s.stats.realizations) / s.stats.wall_s,
              static_cast<double>(s.file_bytes) / 1e6 / s.stats.wall_s);
  if (summary.analysis) std::fputs(format_analysis_table(*summary.analysis).c_str(), stdout);
}

int run_run(const RunArgs& a) {
  if (print_listing(a.listings)) return 0;
  const RunConfig config = config_from_arguments(a);
  for (const std::string& w : resolution_warnings(config))
    std::fprintf(stderr, "gustmc: warning: %s\n", w.c_str());
  if (!a.quiet && is_sum_of_sinusoids(config.generator.method)) {
    // Building the plan of K terms takes long for large K: the work is told before it.
    const double terms = double(sos_term_count(config));
    const double term_samples = terms * double(config.grid.samples) * double(config.realizations) *
                                double(config.components.size());
    if (terms >= 1e4 || term_samples >= 1e13)
      std::fprintf(stderr, "gustmc run: planning %.3g terms per component: %.3g term-samples, a long run\n",
                   terms, term_samples);
  }
  const std::unique_ptr<EnsembleGenerator> generator = make_generator(config);
  const RunEstimate estimate = estimate_run(config, *generator);
  if (!a.quiet) print_header(config, *generator, estimate);

  ProgressReporter progress(config.realizations, stderr,
                            ProgressReporter::mode_for(stderr, a.quiet));
  // SIGINT / SIGTERM (installed by main, interrupt.hpp) exit at once with the temporary file
  // removed until the rename; the flag is set only once the file is complete.
  const RunSummary summary = run_with_analysis(config, *generator, &interrupt_requested(),
                                               [&](std::int64_t done, std::int64_t) { progress.update(done); });
  progress.finish(summary.write.stats.realizations);
  if (!a.quiet) print_summary(config, *generator, summary);
  return 0;
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* sub = app.add_subcommand(
      "run", "generate an ensemble of gust histories into an HDF5 file (built-in default: a "
             "von Karman loads-study ensemble; see --print-default)");
  sub->add_option("config", args->config_file, "TOML configuration file (default: built-in)");
  sub->add_option("--set", args->sets, "override a key: --set run.realizations=64 (repeatable)")
      ->allow_extra_args(false);
  sub->add_option("--realizations", args->range,
                  "generate realizations A:B of the ensemble (bit-identical to those rows of the "
                  "full run)");
  args->output_option =
      sub->add_option("--output,-o", args->output, "output file (same as --set output.path=FILE)");
  sub->add_option("--backend", args->backend,
                  "cpu | cuda | auto (same as --set generator.backend=...; auto: the GPU when one "
                  "is present and the method is ported)");
  sub->add_flag("--quiet,-q", args->quiet, "no progress, no summary");
  sub->add_flag("--force", args->force, "overwrite an existing output file");
  sub->add_flag("--print-default", args->listings.print_default, "print the built-in job as a TOML file");
  sub->add_flag("--list-methods", args->listings.list_methods,
                "print the generator.method values, one per line: the model each realizes, what it "
                "is, its error bound");
  sub->add_flag("--list-keys", args->listings.list_keys, "print every configuration key");
  on_run(sub, [args] { return run_run(*args); });
}

}  // namespace gustmc::cli
