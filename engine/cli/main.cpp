// gustmc command line: subcommands are registered by engine/cli/*_command.cpp.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "gustmc/cuda_analysis.hpp"
#include "gustmc/error.hpp"
#include "gustmc/generator_factory.hpp"
#include "gustmc/version.hpp"

int main(int argc, char** argv) {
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
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gustmc: error: %s\n", e.what());
    return 1;
  }
}
