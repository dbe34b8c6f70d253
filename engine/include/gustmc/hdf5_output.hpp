// Streaming HDF5 output of an ensemble (format "gustmc-ensemble", version 1).
//
// Layout (documented in the README; readers must check format_version):
//   /                 attrs: format = "gustmc-ensemble", format_version = 1, gustmc_version,
//                            git_commit, created_utc, samples, realizations, first_realization,
//                            dx_ft, seed, components = "u,v,w,...", and every input of the run
//                            under its configuration key ("turbulence.altitude_ft", ...)
//   /u /v /w /p /q /r float32 [realization][sample], chunked along realizations,
//                     attrs: units, sigma_target, sigma_hat
//   /generator        attrs: the generator's scalar attributes (method, backend, tolerances, ...);
//                     datasets: its vector attributes longer than kMaxVectorAttribute entries
//                     (segmentation tables, filter coefficients)
//
// The file is created as ".<name>.tmp-<pid>" in the target directory and renamed onto the final
// name by commit(); a writer destroyed without commit() removes its temporary file, so a failed or
// interrupted run leaves nothing under the final name.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "gustmc/ensemble.hpp"
#include "gustmc/generator.hpp"
#include "gustmc/run_config.hpp"

namespace gustmc {

inline constexpr std::int64_t ensemble_format_version = 1;
inline constexpr const char* ensemble_format_name = "gustmc-ensemble";
/// Vector attributes longer than this become datasets of /generator.
inline constexpr std::size_t kMaxVectorAttribute = 8;

struct Hdf5WriterOptions {
  std::string path;
  std::vector<Component> components;
  std::int64_t realizations = 0;  ///< rows of each dataset
  std::int64_t samples = 0;       ///< columns
  double chunk_mib = 4;
  Compression compression = Compression::none;
  int deflate_level = 1;
  bool shuffle = false;
  bool fsync = true;
  bool force = false;             ///< replace an existing file at commit()
  /// Rows per chunk are rounded down to a multiple of this (the engine's granule), at least 1.
  std::int64_t row_multiple = 16;
};

/// Writes blocks of realizations (SoA, as the generator produced them) transposed into
/// [realization][sample] datasets, whole chunks at a time. Memory: two staging blocks (the
/// transposed copy of the block being written and of the one being generated) and the chunk
/// caches.
class Hdf5EnsembleWriter final : public BlockSink {
 public:
  /// Checks the target (existing file without force, unwritable directory) and creates the
  /// temporary file with its datasets. Throws Error(io | hdf5, "output.path", ...).
  explicit Hdf5EnsembleWriter(const Hdf5WriterOptions& options);
  ~Hdf5EnsembleWriter() override;
  Hdf5EnsembleWriter(const Hdf5EnsembleWriter&) = delete;
  Hdf5EnsembleWriter& operator=(const Hdf5EnsembleWriter&) = delete;

  std::int64_t chunk_rows() const noexcept;
  std::int64_t chunk_columns() const noexcept;
  const std::string& temporary_path() const noexcept;
  /// The open HDF5 file (an hid_t), for drivers that add their own groups before commit().
  std::int64_t file_id() const noexcept;

  /// Root attributes (the run's inputs and provenance) and the generator group.
  void write_root_attributes(const std::vector<Attribute>& attributes);
  void write_generator_attributes(const std::vector<Attribute>& attributes);
  /// Per-dataset attributes (units, sigma_target, sigma_hat).
  void write_component_attributes(Component c, const std::vector<Attribute>& attributes);

  /// Transposes realizations [begin, end) of the block into the chunk layout (on the engine's
  /// generating threads, cache-hot); write_block then only writes. Thread-safe for disjoint ranges.
  void prepare_rows(std::int64_t row, std::int64_t begin, std::int64_t end,
                    const BatchView<float>& block) override;
  /// The staging row of realization row + r of component c (nullptr for rows past the datasets
  /// or components not written): the engine fills it in its moments pass and prepare_rows then
  /// has nothing left to copy.
  float* row_destination(std::int64_t row, std::int64_t rows, std::int64_t r, Component c) override;
  /// prepare_rows from a granule buffer (rows the engine did not fill are transposed from it).
  void prepare_granule(std::int64_t row, std::int64_t rows, std::int64_t begin, std::int64_t end,
                       const BatchView<float>& granule) override;
  /// False: once prepared (prepare_rows or prepare_granule), write_block reads only its staging
  /// buffers (a block it was not prepared for is still transposed from `block`).
  bool reads_block() const override { return false; }
  /// Writes the block's rows: transposes whatever prepare_rows did not, then whole chunks of an
  /// uncompressed dataset straight to their (early-allocated, 4 KiB-aligned) file addresses, with
  /// O_DIRECT where the file system allows it, and the rest through H5Dwrite and the chunk cache.
  void write_block(std::int64_t row, std::int64_t count, const BatchView<float>& block) override;

  /// Closes, fsyncs (file and directory), renames onto `path`. Throws on any failure (the
  /// temporary file is then removed).
  void commit();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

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
  /// Receives every block too (prepare_rows on the generating threads, write_block on the writer
  /// thread after the file's write_block), all realizations of the run.
  BlockSink* also = nullptr;
  /// Rows kept in the datasets: the first `stored_realizations` realizations of the run (all when
  /// negative; 0 leaves empty [0, samples] datasets that still carry the sigma attributes). The
  /// root attribute `realizations` is the rows kept, `run_realizations` the realizations run.
  std::int64_t stored_realizations = -1;
  /// Called with the open file (an hid_t) once the datasets and attributes exist, before the run.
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

/// Reads format and format_version of an existing file; throws Error(hdf5) if it is not a
/// gustmc-ensemble file of a version this build understands.
std::int64_t check_ensemble_file(const std::string& path);

}  // namespace gustmc
