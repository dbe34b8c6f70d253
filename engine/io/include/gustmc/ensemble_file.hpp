// The gustmc-ensemble HDF5 file (format version 1, docs/file-format.md): the streaming writer, the
// attributes of an open file, and the reader of its blocks.
//
// Layout (readers must check format_version):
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
#include <utility>
#include <vector>

#include "gustmc/block_sink.hpp"
#include "gustmc/generator.hpp"
#include "gustmc/name_table.hpp"

namespace gustmc {

inline constexpr std::int64_t ensemble_format_version = 1;
inline constexpr const char* ensemble_format_name = "gustmc-ensemble";
/// Vector attributes longer than this become datasets of /generator.
inline constexpr std::size_t kMaxVectorAttribute = 8;

enum class Compression { none, deflate };
inline constexpr NameTable<Compression, 2> compression_names{
    {{Compression::none, "none"}, {Compression::deflate, "deflate"}}};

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
class Hdf5EnsembleWriter final : public BlockSink, private GranuleConsumer {
 public:
  /// Checks the target (existing file without force, unwritable directory) and creates the
  /// temporary file with its datasets. Throws Error(io | hdf5, "output.path", ...).
  explicit Hdf5EnsembleWriter(const Hdf5WriterOptions& options);
  ~Hdf5EnsembleWriter() override;
  Hdf5EnsembleWriter(const Hdf5EnsembleWriter&) = delete;
  Hdf5EnsembleWriter& operator=(const Hdf5EnsembleWriter&) = delete;

  std::int64_t chunk_rows() const noexcept;
  std::int64_t chunk_columns() const noexcept;
  /// The chunk shape {rows, columns} a writer with `options` chooses (before any file exists).
  static std::pair<std::int64_t, std::int64_t> chunk_shape(const Hdf5WriterOptions& options);
  const std::string& temporary_path() const noexcept;
  /// The open HDF5 file (an hid_t), for drivers that add their own groups before commit().
  std::int64_t file_id() const noexcept;

  /// Root attributes (the run's inputs and provenance) and the generator group.
  void write_root_attributes(const std::vector<Attribute>& attributes);
  void write_generator_attributes(const std::vector<Attribute>& attributes);
  /// Per-dataset attributes (units, sigma_target, sigma_hat).
  void write_component_attributes(Component c, const std::vector<Attribute>& attributes);

  /// False: once prepared, write_block reads only its staging buffers (a block it was not
  /// prepared for is still transposed from `block`).
  SinkCapabilities capabilities() const override;
  /// Transposes each granule into the chunk layout on the scheduler's generating threads, while
  /// it is cache-hot; write_block then only writes. Thread-safe for disjoint spans.
  GranuleConsumer* granule_consumer() override { return this; }
  /// Writes the block's rows: transposes whatever was not prepared, then whole chunks of an
  /// uncompressed dataset straight to their (early-allocated, 4 KiB-aligned) file addresses, with
  /// O_DIRECT where the file system allows it, and the rest through H5Dwrite and the chunk cache.
  void write_block(std::int64_t row, std::int64_t count, const BatchView<float>& block) override;

  /// Closes, fsyncs (file and directory), renames onto `path`. Throws on any failure (the
  /// temporary file is then removed).
  void commit();

 private:
  /// The staging row of realization span.row + r of component c (nullptr for rows past the
  /// datasets or components not written): the scheduler fills it in its moments pass and
  /// prepare_granule then has nothing left to copy.
  float* row_destination(const GranuleSpan& span, std::int64_t r, Component c) override;
  /// The rows of the granule the scheduler did not fill are transposed from `view`.
  void prepare_granule(const GranuleSpan& span, const BatchView<float>& view) override;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Writes `attributes` on the root group of the open file `file_id` (an hid_t of an ensemble file:
/// Hdf5EnsembleWriter::file_id()), replacing existing ones of the same names.
void write_file_attributes(std::int64_t file_id, const std::vector<Attribute>& attributes);
/// Writes `attributes` on the dataset of component `c` of the open file `file_id`.
void write_dataset_attributes(std::int64_t file_id, Component c, const std::vector<Attribute>& attributes);

/// Reads format and format_version of an existing file; throws Error(hdf5) if it is not a
/// gustmc-ensemble file of a version this build understands.
std::int64_t check_ensemble_file(const std::string& path);

/// Reads a stored gustmc-ensemble file: its attributes, and blocks of realizations in the SoA
/// layout the generators write ([sample][ld], realizations fastest).
class EnsembleFileReader {
 public:
  /// Opens `path` read-only (check_ensemble_file first); throws Error(io | hdf5, path, ...).
  explicit EnsembleFileReader(const std::string& path);
  ~EnsembleFileReader();
  EnsembleFileReader(const EnsembleFileReader&) = delete;
  EnsembleFileReader& operator=(const EnsembleFileReader&) = delete;

  const std::vector<Attribute>& root_attributes() const noexcept;
  /// The /generator group's attributes, its vector datasets included.
  const std::vector<Attribute>& generator_attributes() const noexcept;
  /// From the root attributes components, realizations (rows) and samples; throws Error(hdf5)
  /// when they are missing.
  std::vector<Component> components() const;
  std::int64_t rows() const;
  std::int64_t samples() const;
  /// Rows [r0, r0 + out.n_realizations) of every component of `out` (columns of [sample][ld]).
  void read_block(std::int64_t r0, const BatchView<float>& out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gustmc
