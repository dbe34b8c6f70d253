// `gustmc run` as library calls: the ensemble streamed into a gustmc-ensemble file with its
// provenance, and the whole job with the in-situ analysis (on the CPU, or on a registered device
// backend for statistics-only runs) written as /analysis before the file is committed.
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "gustmc/analysis_results.hpp"
#include "gustmc/block_scheduler.hpp"
#include "gustmc/block_sink.hpp"
#include "gustmc/generator.hpp"
#include "gustmc/run_config.hpp"

namespace gustmc {

/// What write_ensemble_hdf5 did.
struct EnsembleWriteSummary {
  std::string path;
  EnsembleRunStats stats;
  std::int64_t chunk_rows = 0, chunk_columns = 0;
  std::uint64_t file_bytes = 0;
  std::vector<double> sigma_target;  ///< per stats.moments entry, from the spectrum
  double setup_s = 0;   ///< creating the file, its datasets (chunks allocated) and attributes
  double finish_s = 0;  ///< after the last block: sigma attributes, close, fsync, rename
};

/// Optional parts of write_ensemble_hdf5 for drivers that add to the run (the in-situ analysis).
struct EnsembleWriteExtras {
  /// Receives every block too (its granule consumer on the generating threads, write_block on the
  /// writer thread after the file's write_block), all realizations of the run.
  BlockSink* also = nullptr;
  /// Rows kept in the datasets: the first `stored_realizations` realizations of the run (all when
  /// negative; 0 leaves empty [0, samples] datasets that still carry the sigma attributes). The
  /// root attribute `realizations` is the rows kept, `run_realizations` the realizations run.
  std::int64_t stored_realizations = -1;
  /// Called with the open file (Hdf5EnsembleWriter::file_id()) once the datasets and attributes
  /// exist, before the run.
  std::function<void(std::int64_t file_id)> before_run;
  /// Called with the open file after the last block and the sigma attributes, before commit().
  std::function<void(std::int64_t file_id)> before_commit;
};

/// The whole `gustmc run` job as a library call: builds the writer for `config.output`, records
/// provenance (gustmc version, git commit, every input, derived sigma and L, the generator's
/// attributes), runs the ensemble with double buffering and commits the file. `cancel` and
/// `progress` are passed to run_ensemble. Nothing is left under the final name on failure.
EnsembleWriteSummary write_ensemble_hdf5(
    const RunConfig& config, const EnsembleGenerator& generator,
    const std::atomic<bool>* cancel = nullptr,
    std::function<void(std::int64_t, std::int64_t)> progress = {},
    const EnsembleWriteExtras& extras = {});

/// What a run will take, before it starts (estimate_run).
struct RunEstimate {
  std::int64_t stored_realizations = 0;  ///< rows of the datasets
  std::int64_t block_realizations = 0;   ///< realizations per block
  int threads = 1;
  double file_bytes = 0;    ///< the output file as written: chunks (edge chunks whole), /loads, /analysis
  double memory_bytes = 0;  ///< the run's buffers: staging blocks, granule buffers, loads blocks
  double samples = 0;       ///< realizations x samples x components generated
  double term_samples = 0;  ///< sum-of-sinusoids terms x samples x realizations (0 for filters)
};

/// The estimate of `gustmc run`'s file and memory from the configuration and the generator
/// (docs/options.md#blocks-threads-and-memory), within a few per cent of the file written.
RunEstimate estimate_run(const RunConfig& config, const EnsembleGenerator& generator);

/// Refuses (Error(invalid_input), naming the key, both sizes and the limit) a run whose file
/// exceeds the free space of the output's file system (uncompressed output) or whose buffers
/// exceed the memory available (MemAvailable, and the cgroup's limit where one is set).
void check_run_limits(const RunConfig& config, const RunEstimate& estimate);

/// What `gustmc run` did: the file written and, with analysis.enabled, the in-situ analysis.
struct RunSummary {
  EnsembleWriteSummary write;
  std::optional<AnalysisResults> analysis;
};

/// The whole `gustmc run` job: the ensemble streamed to `config.output.path` (every realization,
/// or with output.store = statistics only the first output.keep_histories), the loads model's
/// response histories as /loads/<output> [realization][sample] (loads.store_histories), and the
/// in-situ analysis written as /analysis before the file is committed under its final name.
RunSummary run_with_analysis(const RunConfig& config, const EnsembleGenerator& generator,
                             const std::atomic<bool>* cancel = nullptr,
                             std::function<void(std::int64_t, std::int64_t)> progress = {});

}  // namespace gustmc
