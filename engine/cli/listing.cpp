// The listings of the configuration: the built-in job, the generator methods, the keys.
#include <cstdio>
#include <string>

#include "commands.hpp"
#include "gustmc/method.hpp"
#include "gustmc/run_config.hpp"

namespace gustmc::cli {

const ListingFlags& add_listing_flags(CLI::App& app) {
  static ListingFlags flags;
  app.add_flag("--print-default", flags.print_default,
               "print the built-in job as a TOML file (as gustmc run --print-default)");
  app.add_flag("--list-methods", flags.list_methods,
               "print the generator.method values, one per line: the model each realizes, what it "
               "is, its error bound");
  app.add_flag("--list-keys", flags.list_keys, "print every configuration key, its unit and range");
  return flags;
}

bool print_listing(const ListingFlags& flags) {
  if (flags.print_default) {
    std::fputs(default_run_config_toml().c_str(), stdout);
    return true;
  }
  if (flags.list_methods) {
    for (const MethodInfo& m : method_registry) {
      if (m.internal) continue;
      const char* model = !m.model ? "any" : *m.model == Model::dryden ? "dryden" : "von-karman";
      std::printf("%-20s %-10s %s; %s\n", std::string(m.name).c_str(), model,
                  std::string(m.summary).c_str(), std::string(m.error_bound).c_str());
    }
    return true;
  }
  if (flags.list_keys) {
    for (const ConfigKey& k : run_config_keys())
      std::printf("%-34s %s\n", k.name.c_str(), k.help.c_str());
    return true;
  }
  return false;
}

}  // namespace gustmc::cli
