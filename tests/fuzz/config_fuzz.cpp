// libFuzzer target for the configuration parser: any TOML text through RunSettings::merge_toml and
// resolve_run_config. A rejected input must end in one gustmc::Error; any other exception, a
// crash or a sanitizer report is a finding (run_config_fuzz.sh builds it with ASan + UBSan).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "gustmc/error.hpp"
#include "gustmc/run_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    gustmc::RunSettings settings;
    settings.merge_toml(text, "fuzz.toml");
    (void)gustmc::resolve_run_config(settings);
  } catch (const gustmc::Error&) {
  }
  return 0;
}
