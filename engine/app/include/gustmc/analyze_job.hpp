// `gustmc analyze` as a library call: the analysis of a stored gustmc-ensemble file with the
// configuration recorded in it, written as its /analysis.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "gustmc/analysis_results.hpp"
#include "gustmc/run_config.hpp"

namespace gustmc {

struct FileAnalysis {
  RunConfig config;          ///< reconstructed from the file's attributes (+ overrides)
  AnalysisResults results;
};

struct AnalyzeOptions {
  std::vector<std::string> overrides;  ///< analysis.* / loads.* keys, "key=value"
  std::int64_t block_realizations = 0;  ///< realizations read per block (0: ~32 MiB)
  /// Where the new /analysis goes (analysis_file.hpp): a copy of the input named `output`, or
  /// the input itself with `in_place`. Neither: nothing is written (the results are returned).
  std::string output;
  bool in_place = false;
  bool force = false;  ///< replace an existing `output`
  std::function<void(std::int64_t, std::int64_t)> progress;
};

/// Reads the gustmc-ensemble file `path` in blocks, runs the analysis of ensemble_analysis.hpp
/// with the file's own configuration (analysis.* / loads.* keys overridden by
/// `options.overrides`), then writes the copy with the new /analysis (write_analysis_file): the
/// input is never modified unless `options.in_place`, and then replaced by rename, so it holds
/// the old analysis or the new one. The root's analysis.* / loads.* attributes of the copy are
/// those of the analysis it holds. Refuses (before any write) a file whose datasets do not match
/// its realizations / samples attributes or that holds a NaN or infinite sample. Throws
/// Error(io | hdf5 | invalid_input) naming the file or key at fault.
FileAnalysis analyze_ensemble(const std::string& path, const AnalyzeOptions& options);

/// The same, in place (`options.in_place`), with these overrides and block size.
FileAnalysis analyze_ensemble_file(const std::string& path, const std::vector<std::string>& overrides,
                                   std::int64_t block_realizations = 0,
                                   const std::function<void(std::int64_t, std::int64_t)>& progress = {});

}  // namespace gustmc
