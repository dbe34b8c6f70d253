// `gustmc analyze FILE (-o OUT | --in-place)`: the exceedance and loads analysis of a stored
// ensemble, streamed over the file in blocks of realizations, written as /analysis of a copy of
// FILE (or of FILE itself, replaced by rename, with --in-place) and summarised on stdout.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "gustmc/analyze_job.hpp"
#include "gustmc/error.hpp"
#include "gustmc/progress.hpp"

namespace gustmc::cli {
namespace {

struct AnalyzeArgs {
  std::string file, output;
  std::vector<std::string> sets;
  std::int64_t block = 0;
  bool quiet = false, in_place = false, force = false;
  CLI::Option* output_option = nullptr;
};

int run_analyze(const AnalyzeArgs& a) {
  const bool to_copy = a.output_option->count() > 0;
  if (to_copy && a.in_place)
    throw Error(Errc::invalid_input, "-o", "give -o OUT or --in-place, not both");
  if (!to_copy && !a.in_place)
    throw Error(Errc::invalid_input, a.file,
                "gustmc analyze does not modify its input unless asked: give -o OUT (a copy of "
                "the file with the new /analysis) or --in-place (the file replaced by that copy)");
  if (to_copy && a.output.empty()) throw Error(Errc::invalid_input, "-o", "the output path is empty");
  std::unique_ptr<ProgressReporter> progress;
  AnalyzeOptions o;
  o.overrides = a.sets;
  o.block_realizations = a.block;
  o.output = a.output;
  o.in_place = a.in_place;
  o.force = a.force;
  o.progress = [&](std::int64_t done, std::int64_t total) {
    if (!progress)
      progress = std::make_unique<ProgressReporter>(total, stderr,
                                                    ProgressReporter::mode_for(stderr, a.quiet));
    progress->update(done);
  };
  FileAnalysis fa = analyze_ensemble(a.file, o);
  if (progress) progress->finish(fa.results.realizations);
  if (!a.quiet) {
    std::printf("%s: /analysis written\n", (a.in_place ? a.file : a.output).c_str());
    std::fputs(format_analysis_table(fa.results).c_str(), stdout);
  }
  return 0;
}

}  // namespace

void add_analyze_command(CLI::App& app) {
  auto args = std::make_shared<AnalyzeArgs>();
  CLI::App* sub = app.add_subcommand(
      "analyze", "exceedance, PSD and loads analysis of a gustmc-ensemble file (the same as the "
                 "in-situ analysis of gustmc run), written as /analysis of a copy (-o) or of the "
                 "file itself (--in-place)");
  sub->add_option("file", args->file, "gustmc-ensemble HDF5 file (read only, unless --in-place)")
      ->required();
  args->output_option = sub->add_option(
      "--output,-o", args->output, "the file written: a copy of FILE with the new /analysis");
  sub->add_flag("--in-place", args->in_place,
                "replace FILE's /analysis (through a copy renamed onto FILE: FILE holds the old "
                "analysis or the new one, never a partial one)");
  sub->add_flag("--force", args->force, "overwrite an existing output file");
  sub->add_option("--set", args->sets,
                  "override an analysis.* or loads.* key: --set analysis.levels_sigma=[0,1,2,3]")
      ->allow_extra_args(false);
  sub->add_option("--block", args->block, "realizations read per block (0: ~32 MiB)")
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--quiet,-q", args->quiet, "no progress, no table");
  on_run(sub, [args] { return run_analyze(*args); });
}

}  // namespace gustmc::cli
