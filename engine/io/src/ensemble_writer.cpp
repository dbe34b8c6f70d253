// Hdf5EnsembleWriter: the file's set-up (target, chunk shape, datasets, direct chunk addresses),
// its attributes, the granules' rows into the staging buffers, the blocks' writes and the commit.
#include "ensemble_writer_impl.hpp"

namespace gustmc {

Hdf5EnsembleWriter::Hdf5EnsembleWriter(const Hdf5WriterOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.options = options;
  quiet_hdf5();
  m.create_temporary_file();
  m.choose_chunk_shape();
  m.create_file_and_datasets();
  if (m.direct_chunks) m.locate_direct_chunks();
  if (!m.direct_chunks) m.stage_stride = static_cast<std::size_t>(m.stage_rows * options.samples);
  if (m.direct_chunks) m.open_direct_streams();
  m.generator_group = checked(
      H5Gcreate2(m.file.get(), "generator", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
      "cannot create group 'generator'");
  const std::int64_t version = ensemble_format_version;
  write_root_attributes({{"format", std::string(ensemble_format_name)},
                         {"format_version", version},
                         {"created_utc", utc_now()}});
}

// The target is checked (a regular file or nothing; an existing one only with force) and the
// temporary file ".<name>.tmp-<pid>" created in the target's directory (output_target.hpp): the
// rename in commit() is then atomic, and nothing is ever under the final name before the file is
// complete.
void Hdf5EnsembleWriter::Impl::create_temporary_file() {
  output = std::make_unique<TemporaryOutput>(options.path, options.force, "output.path");
  temp_path = output->temporary_path();
}

// Chunks: whole rows (all samples of a realization) when a row fits the target; rows per chunk a
// multiple of the engine's granule, so every block the engine writes covers whole chunks.
std::pair<std::int64_t, std::int64_t> Hdf5EnsembleWriter::chunk_shape(const Hdf5WriterOptions& options) {
  const std::int64_t row_bytes = options.samples * static_cast<std::int64_t>(sizeof(float));
  const auto chunk_target = static_cast<std::int64_t>(options.chunk_mib * 1048576.0);
  const std::int64_t rm = std::max<std::int64_t>(options.row_multiple, 1);
  if (row_bytes <= chunk_target) {
    std::int64_t rows = chunk_target / row_bytes;
    rows = rows >= rm ? rows / rm * rm : rows;
    return {std::clamp<std::int64_t>(rows, 1, std::max<std::int64_t>(options.realizations, 1)),
            options.samples};
  }
  return {1, std::max<std::int64_t>(chunk_target / 4, 1)};
}

void Hdf5EnsembleWriter::Impl::choose_chunk_shape() {
  const auto [rows, columns] = chunk_shape(options);
  chunk[0] = static_cast<hsize_t>(rows);
  chunk[1] = static_cast<hsize_t>(columns);
  // No rows at all (only statistics kept): empty contiguous datasets, which still carry the
  // attributes.
  direct_chunks = !empty() && options.compression == Compression::none &&
                  chunk[1] == static_cast<hsize_t>(options.samples);
  stage_rows = chunk[1] == static_cast<hsize_t>(options.samples) ? static_cast<std::int64_t>(chunk[0]) : 1;
  stage_stride = static_cast<std::size_t>(stage_rows * options.samples);
  if (direct_chunks) stage_stride = round_up(chunk_bytes(), kDirectAlign) / sizeof(float);
}

void Hdf5EnsembleWriter::Impl::create_file_and_datasets() {
  const std::size_t chunks_across =
      (static_cast<std::size_t>(options.samples) + chunk[1] - 1) / chunk[1];
  // Chunks of the direct path start on kDirectAlign boundaries (metadata stays unaligned; the
  // gaps cost < 4 KiB per chunk).
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (direct_chunks)
    check(H5Pset_alignment(fapl.get(), std::min<hsize_t>(chunk_bytes(), 65536), kDirectAlign),
          "cannot set the chunk alignment");
  file = checked(H5Fcreate(temp_path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), H5Fclose,
                   "cannot create HDF5 file '" + temp_path + "'");

  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  check(H5Pset_chunk(dcpl.get(), 2, chunk), "cannot set the chunk shape");
  check(H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_NEVER), "cannot set the fill time");
  // Every chunk gets its file space now (nothing is written: no fill), so its address is known
  // before the data arrives.
  if (direct_chunks)
    check(H5Pset_alloc_time(dcpl.get(), H5D_ALLOC_TIME_EARLY), "cannot set the allocation time");
  if (options.compression == Compression::deflate) {
    if (options.shuffle) check(H5Pset_shuffle(dcpl.get()), "cannot enable shuffle");
    check(H5Pset_deflate(dcpl.get(), static_cast<unsigned>(options.deflate_level)),
          "cannot enable deflate");
  }
  // A chunk cache holding the row of chunks being filled (plus one), so that a block that does not
  // end on a chunk boundary never makes HDF5 read back, re-filter and rewrite a partial chunk.
  Handle dapl(H5Pcreate(H5P_DATASET_ACCESS), H5Pclose);
  check(H5Pset_chunk_cache(dapl.get(), 10007, chunk_bytes() * (chunks_across + 1), 1.0),
        "cannot size the chunk cache");
  const hsize_t dims[2] = {static_cast<hsize_t>(options.realizations),
                           static_cast<hsize_t>(options.samples)};
  Handle space(H5Screate_simple(2, dims, nullptr), H5Sclose);
  for (Component c : options.components) {
    const std::string name(component_name(c));
    datasets[static_cast<int>(c)] =
        checked(H5Dcreate2(file.get(), name.c_str(), H5T_IEEE_F32LE, space.get(), H5P_DEFAULT,
                           empty() ? H5P_DEFAULT : dcpl.get(), empty() ? H5P_DEFAULT : dapl.get()),
                H5Dclose, "cannot create dataset '" + name + "'");
  }
}

// Every chunk's file address, known before the data arrive (early allocation): the writer puts
// each whole chunk there itself. Any other layout than expected falls back to HDF5's writes.
void Hdf5EnsembleWriter::Impl::locate_direct_chunks() {
  const std::int64_t n_chunks =
      (options.realizations + static_cast<std::int64_t>(chunk[0]) - 1) /
      static_cast<std::int64_t>(chunk[0]);
  for (std::size_t ci = 0; ci < options.components.size() && direct_chunks; ++ci) {
    const hid_t ds = datasets[static_cast<int>(options.components[ci])].get();
    auto& table = chunk_address[ci];
    table.resize(static_cast<std::size_t>(n_chunks));
    for (std::int64_t k = 0; k < n_chunks; ++k) {
      const hsize_t offset[2] = {static_cast<hsize_t>(k) * chunk[0], 0};
      unsigned mask = 0;
      haddr_t addr = HADDR_UNDEF;
      hsize_t size = 0;
      if (H5Dget_chunk_info_by_coord(ds, offset, &mask, &addr, &size) < 0 || addr == HADDR_UNDEF ||
          size != chunk_bytes()) {
        direct_chunks = false;  // not the layout expected: HDF5 writes the chunks itself
        break;
      }
      table[static_cast<std::size_t>(k)] = addr;
    }
  }
}

void Hdf5EnsembleWriter::Impl::open_direct_streams() {
  plain_fd = ::open(temp_path.c_str(), O_WRONLY);
  if (plain_fd < 0) fail("cannot open '" + temp_path + "' for writing", errno);
  // tmpfs and some network file systems refuse O_DIRECT: buffered writes then.
  direct_fd = ::open(temp_path.c_str(), O_WRONLY | O_DIRECT);
  // The chunks' blocks allocated now (unwritten extents, no data written): every chunk write
  // is then an overwrite inside the file, which ext4 runs under a shared inode lock and
  // without waiting, instead of one extending write at a time. HDF5 truncates the file to its
  // end of allocation at close, which lies past the last chunk. Where the file system cannot
  // (EOPNOTSUPP) or the disk is full, the writes extend the file as before (and report ENOSPC).
  std::uint64_t end = 0;
  for (std::size_t ci = 0; ci < options.components.size(); ++ci)
    for (std::uint64_t a : chunk_address[ci]) end = std::max<std::uint64_t>(end, a + chunk_bytes());
  if (end > 0) (void)::fallocate(plain_fd, 0, 0, static_cast<off_t>(end));
}

Hdf5EnsembleWriter::~Hdf5EnsembleWriter() = default;

std::int64_t Hdf5EnsembleWriter::chunk_rows() const noexcept {
  return static_cast<std::int64_t>(impl_->chunk[0]);
}
std::int64_t Hdf5EnsembleWriter::chunk_columns() const noexcept {
  return static_cast<std::int64_t>(impl_->chunk[1]);
}
const std::string& Hdf5EnsembleWriter::temporary_path() const noexcept { return impl_->temp_path; }
std::int64_t Hdf5EnsembleWriter::file_id() const noexcept {
  return static_cast<std::int64_t>(impl_->file.get());
}

void Hdf5EnsembleWriter::write_root_attributes(const std::vector<Attribute>& attributes) {
  for (const Attribute& a : attributes) write_attribute(impl_->file.get(), a, false);
}

void Hdf5EnsembleWriter::write_generator_attributes(const std::vector<Attribute>& attributes) {
  for (const Attribute& a : attributes) write_attribute(impl_->generator_group.get(), a, true);
}

void Hdf5EnsembleWriter::write_component_attributes(Component c,
                                                    const std::vector<Attribute>& attributes) {
  const Handle& ds = impl_->datasets[static_cast<int>(c)];
  if (!ds.valid()) return;
  for (const Attribute& a : attributes) write_attribute(ds.get(), a, false);
}

SinkCapabilities Hdf5EnsembleWriter::capabilities() const {
  SinkCapabilities caps;
  caps.reads_block = false;
  return caps;
}

void Hdf5EnsembleWriter::prepare_granule(const GranuleSpan& span, const BatchView<float>& view) {
  Impl& m = *impl_;
  const std::int64_t row = span.row, begin = span.begin, end = span.end;
  if (row < 0 || begin < 0 || end <= begin || row + end > m.options.realizations ||
      view.n_samples != m.options.samples)
    return;  // write_block reports it
  Staging* st = m.find_or_acquire(row, std::max(span.rows, end));
  // The engine copied the rows already (row_destination) in its moments pass.
  if (!st->engine_filled.load()) {
    float* dst[16];
    for (std::size_t ci = 0; ci < m.options.components.size(); ++ci)
      for (std::int64_t r0 = 0; r0 < end - begin; r0 += 16) {
        const std::int64_t rows = std::min<std::int64_t>(16, end - begin - r0);
        for (std::int64_t i = 0; i < rows; ++i) dst[i] = m.stage_row(*st, ci, row + begin + r0 + i);
        copy_realizations_to_rows(view[m.options.components[ci]], view.ld, m.options.samples, r0,
                                  rows, dst);
      }
  }
  m.rows_prepared(*st, row, begin, end);
}

float* Hdf5EnsembleWriter::row_destination(const GranuleSpan& span, std::int64_t r, Component c) {
  Impl& m = *impl_;
  const std::int64_t row = span.row;
  const auto it = std::find(m.options.components.begin(), m.options.components.end(), c);
  if (it == m.options.components.end() || row < 0 || r < 0 || row + r >= m.options.realizations)
    return nullptr;
  Staging* st = m.find_or_acquire(row, std::max(span.rows, r + 1));
  st->engine_filled = true;
  return m.stage_row(*st, static_cast<std::size_t>(it - m.options.components.begin()), row + r);
}

void Hdf5EnsembleWriter::write_block(std::int64_t row, std::int64_t count,
                                     const BatchView<float>& block) {
  Impl& m = *impl_;
  if (row < 0 || count < 1 || row + count > m.options.realizations ||
      block.n_samples != m.options.samples)
    throw Error(Errc::invalid_input, "block",
                "rows [" + std::to_string(row) + ", " + std::to_string(row + count) +
                    ") do not fit the datasets");
  Staging* st = m.find_or_acquire(row, count);
  // Released whatever happens, so a later block finds a free buffer.
  struct Release {
    Impl& m;
    Staging* st;
    ~Release() {
      m.wait_writes(*st);  // no chunk write may still read it
      std::lock_guard lock(m.staging_mutex);
      st->row = -1;
      st->prepared = 0;
      st->engine_filled = false;
    }
  } release{m, st};
  // Not (fully) prepared by the engine's threads: transpose here.
  if (st->prepared.load() != count) {
    (void)m.wait_writes(*st);  // the chunks written early are rewritten with the same values
    m.transpose_into(*st, block, row, 0, count);
  }

  std::vector<Impl::WholeChunk> whole;
  for (std::size_t ci = 0; ci < m.options.components.size(); ++ci)
    m.write_component(*st, ci, row, count, whole);
  m.finish_block(*st, row, count, whole);
}

// Component ci of the block's rows [row, row + count): whole chunks of the direct path are
// collected in `whole` (written by finish_block), partly covered ones go through HDF5 now.
void Hdf5EnsembleWriter::Impl::write_component(Staging& st_ref, std::size_t ci, std::int64_t row,
                                               std::int64_t count, std::vector<WholeChunk>& whole) {
  Staging* st = &st_ref;
  const std::int64_t N = options.samples;
  const std::int64_t cr = static_cast<std::int64_t>(chunk[0]);
  const std::int64_t R = options.realizations;
  const Component c = options.components[ci];
  const hid_t ds = datasets[static_cast<int>(c)].get();
  auto failed = [&] {
    fail("writing realizations [" + std::to_string(row) + ", " + std::to_string(row + count) +
             ") of '" + std::string(component_name(c)) + "' to '" + temp_path + "' failed",
         errno ? errno : EIO);
  };
  // Rows [r, r1) from the staging buffer through HDF5 (its chunk cache holds a partly filled
  // chunk until the next block completes it).
  auto hdf5_rows = [&](std::int64_t r, std::int64_t r1) {
    const hsize_t start[2] = {static_cast<hsize_t>(r), 0};
    const hsize_t shape[2] = {static_cast<hsize_t>(r1 - r), static_cast<hsize_t>(N)};
    Handle mem(H5Screate_simple(2, shape, nullptr), H5Sclose);
    Handle file_space(H5Dget_space(ds), H5Sclose);
    check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, shape, nullptr),
          "cannot select rows");
    errno = 0;
    if (H5Dwrite(ds, H5T_NATIVE_FLOAT, mem.get(), file_space.get(), H5P_DEFAULT,
                 stage_row(*st, ci, r)) < 0)
      failed();
  };
  if (direct_chunks) {
    // Whole chunks (the last one of the dataset may stop at R) straight to their addresses,
    // after this loop; a chunk the block covers only in part goes through HDF5 now.
    for (std::int64_t k = row / cr; k * cr < row + count; ++k) {
      const std::int64_t c0 = k * cr, c1 = std::min((k + 1) * cr, R);
      if (c0 >= row && c1 <= row + count) {
        {
          std::lock_guard lock(chunk_mutex);
          if (st->chunk_queued[static_cast<std::size_t>(k - st->chunk0)]) continue;  // written early
        }
        float* data = stage_row(*st, ci, c0);
        // Rows past the dataset's end in its edge chunk: zeros, so the file's bytes are
        // deterministic.
        if (c1 - c0 < cr)
          std::memset(data + (c1 - c0) * N, 0,
                      static_cast<std::size_t>((cr - (c1 - c0)) * N) * sizeof(float));
        whole.push_back({ci, k, data});
      } else {
        hdf5_rows(std::max(c0, row), std::min(c1, row + count));
      }
    }
    return;
  }
  // Filtered or column-split chunks: the staging rows are contiguous (stride = chunk), so
  // whole chunks of an unfiltered dataset still go by H5Dwrite_chunk and the rest by H5Dwrite
  // through the sized chunk cache.
  std::int64_t r = row;
  if (options.compression == Compression::none && chunk[1] == static_cast<hsize_t>(N)) {
    for (; r % cr == 0 && r + cr <= row + count; r += cr) {
      const hsize_t offset[2] = {static_cast<hsize_t>(r), 0};
      errno = 0;
      if (H5Dwrite_chunk(ds, H5P_DEFAULT, 0, offset,
                         static_cast<std::size_t>(cr * N) * sizeof(float),
                         stage_row(*st, ci, r)) < 0)
        failed();
    }
  }
  // Rows of one contiguous stretch of the staging buffer (its chunks follow each other
  // without gaps here).
  if (r < row + count) hdf5_rows(r, row + count);
}

// The whole chunks not written early go to the chunk writers; then the wait for every chunk write
// of the block and the start of the write-back of what went through the page cache.
void Hdf5EnsembleWriter::Impl::finish_block(Staging& st_ref, std::int64_t row, std::int64_t count,
                                            const std::vector<WholeChunk>& whole) {
  Staging* st = &st_ref;
  // kIoStreams writes in flight: one synchronous O_DIRECT stream leaves the device idle between
  // requests.
  for (const WholeChunk& w : whole) enqueue({st, w.component_index, w.chunk_index, w.data});
  if (direct_chunks)
    if (const int err = wait_writes(*st))
      fail("writing realizations [" + std::to_string(row) + ", " + std::to_string(row + count) +
               ") of '" + std::string(component_name(options.components[st->error_component])) +
               "' to '" + temp_path + "' failed",
           err);
  // Start the write-back of what went through the page cache without waiting for it (Linux
  // sync_file_range), so that the final fsync finds little left and the disk works while the
  // next blocks are generated, instead of all at the end. Direct chunk writes are on the device
  // already.
  if (options.fsync && (!direct_chunks || direct_fd < 0 || !direct_ok.load())) {
    void* handle = nullptr;
    if (direct_chunks)
      ::sync_file_range(plain_fd, 0, 0, SYNC_FILE_RANGE_WRITE);
    else if (H5Fget_vfd_handle(file.get(), H5P_DEFAULT, &handle) >= 0 && handle)
      ::sync_file_range(*static_cast<int*>(handle), 0, 0, SYNC_FILE_RANGE_WRITE);
  }
}

void Hdf5EnsembleWriter::commit() {
  Impl& m = *impl_;
  m.stop_io();  // every block's chunk writes were waited for in its write_block
  bool ok = true;
  for (int* fd : {&m.direct_fd, &m.plain_fd})
    if (*fd >= 0) {
      ok &= ::close(*fd) == 0;
      *fd = -1;
    }
  for (Handle& d : m.datasets) ok &= d.close();
  ok &= m.generator_group.close();
  errno = 0;
  ok &= m.file.close();
  if (!ok) fail("closing '" + m.temp_path + "' failed (disk full?)", errno ? errno : EIO);
  m.output->commit(m.options.fsync);
  m.committed = true;
}

}  // namespace gustmc
