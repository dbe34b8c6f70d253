// `gustmc discrete-gust [CONFIG]`: the CS-25.341(a) tuning sweep of the run's loads model (the same
// configuration keys as `gustmc run`, the [discrete_gust] section), a table on stdout and the
// gustmc-discrete-gust HDF5 file.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "gustmc/discrete_gust_job.hpp"
#include "gustmc/run_config.hpp"

namespace gustmc::cli {
namespace {

struct DiscreteGustArgs {
  std::string config_file;
  std::vector<std::string> sets;
  std::string output;
  bool quiet = false, force = false;
};

int run_discrete_gust(const DiscreteGustArgs& a) {
  // Without a file, the built-in job; a file starts from the keys' own defaults.
  RunSettings settings = a.config_file.empty() ? builtin_job_settings() : RunSettings{};
  if (!a.config_file.empty()) settings.merge_toml_file(a.config_file);
  for (const std::string& s : a.sets) settings.set_assignment(s);
  if (!a.output.empty()) settings.set("discrete_gust.path", a.output);
  const RunConfig config = resolve_run_config(settings);
  const DiscreteGustSweep sweep = run_discrete_gust_job(config, a.force);
  if (!a.quiet) {
    std::fputs(format_discrete_gust_table(sweep).c_str(), stdout);
    std::printf("wrote %s: %zu gusts\n", config.discrete_gust_path.c_str(), sweep.responses.size());
  }
  return 0;
}

}  // namespace

void add_discrete_gust_command(CLI::App& app) {
  auto args = std::make_shared<DiscreteGustArgs>();
  CLI::App* sub = app.add_subcommand(
      "discrete-gust",
      "CS-25.341(a) discrete 1-cos gusts through the loads model: the tuning sweep "
      "over the gust gradient, critical gusts and design loads (HDF5 and a table)");
  sub->add_option("config", args->config_file, "TOML configuration file (the keys of gustmc run)");
  sub->add_option("--set", args->sets,
                  "override a key: --set discrete_gust.f_g=1 --set turbulence.altitude_ft=20000")
      ->allow_extra_args(false);
  sub->add_option("--output,-o", args->output,
                  "output file (same as --set discrete_gust.path=FILE)");
  sub->add_flag("--force", args->force, "overwrite an existing output file");
  sub->add_flag("--quiet,-q", args->quiet, "no table");
  on_run(sub, [args] { return run_discrete_gust(*args); });
}

}  // namespace gustmc::cli
