// The small analysis configuration the analysis tests share: u and w, 2000 samples at Dx = 4 ft,
// Welch segments of 256, lags to 64, the example 747 with a 2 s transient skipped; `extra` are
// "key=value" overrides.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "gustmc/run_config.hpp"

namespace gustmc::test {

inline RunConfig small_analysis_config(const std::string& path, std::int64_t realizations,
                                       const std::vector<std::string>& extra = {}) {
  RunSettings s;
  s.set("run.components", std::vector<std::string>{"u", "w"});
  s.set("run.realizations", realizations);
  s.set("run.length_ft", 8000.0);  // 2000 samples at Dx = 4 ft
  s.set("analysis.welch_segment", std::int64_t{256});
  s.set("analysis.max_lag", std::int64_t{64});
  s.set("loads.model", std::string("example-747"));
  s.set("loads.skip_s", 2.0);
  s.set("output.path", path);
  s.set("output.fsync", false);
  for (const std::string& e : extra) s.set_assignment(e);
  return resolve_run_config(s);
}

}  // namespace gustmc::test
