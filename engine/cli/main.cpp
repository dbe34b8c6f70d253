// gustmc command line: subcommands are registered by engine/cli/*_command.cpp.
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <exception>
#include <new>

#include "commands.hpp"
#include "gustmc/cuda_analysis.hpp"
#include "gustmc/error.hpp"
#include "gustmc/generator_factory.hpp"
#include "gustmc/interrupt.hpp"
#include "gustmc/version.hpp"

int main(int argc, char** argv) {
  // Before anything slow (the CUDA probe, the set-up of a run): an interrupt then exits 130 at
  // once, removing the temporary file of an output not yet committed (interrupt.hpp).
  gustmc::install_interrupt_handlers();
  // A file-size limit (ulimit -f) or a full disk must surface as a write error, not kill us.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"gustmc: batch Monte-Carlo atmospheric turbulence (Dryden / von Karman, "
               "MIL-F-8785C, Beal 1993)"};
  app.set_version_flag("--version", std::string(gustmc::version_string) + " (" +
                                        gustmc::git_commit + ")");
  app.require_subcommand(0, 1);
  gustmc::set_device_backend(gustmc::cuda_backend());  // generator.backend = cuda | auto
  gustmc::cli::register_commands(app);
  const gustmc::cli::ListingFlags& listings = gustmc::cli::add_listing_flags(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every malformed command line is bad input, exit 2.
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (gustmc::cli::print_listing(listings)) return 0;
    if (app.get_subcommands().empty()) {
      std::fprintf(stderr, "gustmc: error: a subcommand is required (run, analyze, spectrum, "
                           "discrete-gust); see gustmc --help\n");
      return 2;
    }
    return gustmc::cli::run_selected(app);
  } catch (const gustmc::Error& e) {
    std::fprintf(stderr, "gustmc: error: %s\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "gustmc: error: out of memory (the run's buffers scale with "
                         "run.length_ft, run.block_realizations and run.threads)\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gustmc: error: %s\n", e.what());
    return 1;
  }
}
