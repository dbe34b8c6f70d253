// Subcommand registry of the gustmc CLI. Each *_command.cpp adds one subcommand and its action.
#pragma once
#include <CLI/CLI.hpp>
#include <functional>

namespace gustmc::cli {

/// Registers `sub`'s action; run_selected() calls the action of the parsed subcommand.
void on_run(CLI::App* sub, std::function<int()> action);
void register_commands(CLI::App& app);
int run_selected(CLI::App& app);

/// --print-default, --list-methods, --list-keys: the same listings at the top level and on `run`.
struct ListingFlags {
  bool print_default = false, list_methods = false, list_keys = false;
};
/// Adds the three flags to `app`; the returned flags live as long as the program.
const ListingFlags& add_listing_flags(CLI::App& app);
/// Prints the listings asked for; false when none was.
bool print_listing(const ListingFlags& flags);

// One per subcommand (engine/cli/<name>_command.cpp).
void add_spectrum_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_analyze_command(CLI::App& app);
void add_discrete_gust_command(CLI::App& app);

}  // namespace gustmc::cli
