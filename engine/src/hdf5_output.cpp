#include "gustmc/hdf5_output.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <ctime>
#include <filesystem>
#include <mutex>
#include <system_error>
#include <thread>

#include "gustmc/error.hpp"
#include "hdf5_support.hpp"

namespace gustmc {
namespace {

namespace fs = std::filesystem;

using h5::Handle;

// The shared helpers (hdf5_support.hpp), every failure naming output.path.
[[noreturn]] void fail(const std::string& what, int saved_errno = 0) {
  h5::fail("output.path", what, saved_errno);
}
Handle checked(hid_t id, Handle::Closer close, const std::string& what) {
  return h5::checked(id, close, "output.path", what);
}
void check(herr_t rc, const std::string& what) { h5::check(rc, "output.path", what); }
void write_attribute(hid_t obj, const Attribute& a, bool vectors_as_datasets) {
  h5::write_attribute(obj, a, vectors_as_datasets, kMaxVectorAttribute, "output.path");
}
void quiet_hdf5() { h5::quiet(); }

std::string utc_now() {
  char buf[32];
  std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

void fsync_path(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0) fail("cannot open '" + path + "' to sync it", errno);
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0 && err != EINVAL) fail("fsync of '" + path + "' failed", err);
}

/// O_DIRECT needs the buffer, the file offset and the length aligned to the device's logical
/// block; 4096 covers every current device (and the page size of the buffers).
constexpr std::size_t kDirectAlign = 4096;
/// Chunk writes in flight per block. With the chunks' extents allocated up front (fallocate) the
/// writes are non-extending and run concurrently; measured here, 600 MB in 3.2 MB O_DIRECT
/// writes: 1.2-1.9 GB/s from 2 threads into a growing file, 1.5-2.6 GB/s from 4 into an
/// allocated one. While both cores generate, the deeper queue also hides the writer threads'
/// wake-up latency.
constexpr std::size_t kIoStreams = 4;

std::size_t round_up(std::size_t n, std::size_t m) { return (n + m - 1) / m * m; }

/// pwrite of all `bytes` (a short write is continued). Returns 0 or the errno of the failure.
int pwrite_all(int fd, const void* data, std::size_t bytes, std::uint64_t offset) {
  const char* p = static_cast<const char*>(data);
  while (bytes > 0) {
    const ssize_t n = ::pwrite(fd, p, bytes, static_cast<off_t>(offset));
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (n == 0) return EIO;
    p += n, bytes -= static_cast<std::size_t>(n), offset += static_cast<std::uint64_t>(n);
  }
  return 0;
}

}  // namespace

/// The transposed copy of one block, laid out as the file's chunks: component c, chunk k (counted
/// from the block's first chunk), row i of that chunk at data + (c * chunks + k) * stride + i * N.
/// With direct chunk writes the stride is the chunk rounded up to kDirectAlign, so every chunk
/// starts aligned for O_DIRECT.
struct Staging {
  struct Free {
    void operator()(float* p) const noexcept { std::free(p); }
  };
  std::int64_t row = -1;  ///< first row of the block it holds; -1 = free
  std::int64_t chunk0 = 0, chunks = 0;
  std::atomic<std::int64_t> prepared{0};  ///< rows final (prepare_rows called on them)
  std::atomic<bool> engine_filled{false};  ///< rows handed out by row_destination
  std::unique_ptr<float, Free> data;
  std::size_t capacity = 0;  ///< floats
  // Direct chunk writes started before write_block, as soon as a chunk's rows are all prepared
  // (under Impl::chunk_mutex): rows prepared per chunk (index k - chunk0), chunks queued, and
  // the writes not finished (under Impl::io_mutex) with the first error.
  std::vector<std::int64_t> chunk_rows_prepared;
  std::vector<char> chunk_queued;
  int pending = 0;
  int error = 0;
  std::size_t error_component = 0;
};

struct Hdf5EnsembleWriter::Impl {
  Hdf5WriterOptions options;
  std::string temp_path;
  bool committed = false;
  hsize_t chunk[2] = {1, 1};
  Handle file, generator_group;
  Handle datasets[6];

  // Rows per chunk along the staging layout (1 when a row is split across column chunks) and
  // the floats between consecutive chunks there.
  std::int64_t stage_rows = 1;
  std::size_t stage_stride = 0;
  // Uncompressed whole-row chunks, allocated at creation: the writer puts each whole chunk at its
  // file address itself (O_DIRECT when the file system allows it: no copy into the page cache,
  // which on this VM costs as much CPU as generating the data), HDF5 writes only the metadata.
  bool direct_chunks = false;
  std::vector<std::uint64_t> chunk_address[6];  ///< [component][chunk index along rows]
  int direct_fd = -1, plain_fd = -1;
  std::mutex staging_mutex;
  std::vector<std::unique_ptr<Staging>> staging;

  Staging* find_or_acquire(std::int64_t row, std::int64_t rows);
  void transpose_into(Staging& st, const BatchView<float>& block, std::int64_t row,
                      std::int64_t begin, std::int64_t end);
  float* stage_row(Staging& st, std::size_t component_index, std::int64_t abs_row) const {
    const std::int64_t k = abs_row / stage_rows - st.chunk0;
    return st.data.get() +
           (component_index * static_cast<std::size_t>(st.chunks) + static_cast<std::size_t>(k)) *
               stage_stride +
           static_cast<std::size_t>(abs_row % stage_rows) * static_cast<std::size_t>(options.samples);
  }
  /// Writes one whole chunk at its address; returns 0 or the errno. Thread-safe.
  int write_chunk(std::size_t component_index, std::int64_t chunk_index, const float* data);
  std::atomic<bool> direct_ok{true};  ///< cleared when the file system refuses an O_DIRECT write

  // The chunk writers: kIoStreams threads for the writer's lifetime, fed whole chunks by
  // prepare_rows / prepare_granule (a chunk goes as soon as its rows are final, while the rest
  // of its block is still being generated) and by write_block (the chunks left).
  struct IoJob {
    Staging* st;
    std::size_t component_index;
    std::int64_t chunk_index;
    const float* data;
  };
  std::mutex chunk_mutex;
  std::mutex io_mutex;
  std::condition_variable io_cv, io_done;
  std::deque<IoJob> io_queue;
  std::vector<std::thread> io_threads;
  bool io_stop = false;
  void enqueue(const IoJob& job) {
    {
      std::lock_guard lock(io_mutex);
      if (io_threads.empty())
        for (std::size_t t = 0; t < kIoStreams; ++t) io_threads.emplace_back([this] { io_loop(); });
      ++job.st->pending;
      io_queue.push_back(job);
    }
    io_cv.notify_one();
  }
  void io_loop() {
    for (;;) {
      IoJob job;
      {
        std::unique_lock lock(io_mutex);
        io_cv.wait(lock, [&] { return io_stop || !io_queue.empty(); });
        if (io_stop) return;
        job = io_queue.front();
        io_queue.pop_front();
      }
      const int err = write_chunk(job.component_index, job.chunk_index, job.data);
      std::lock_guard lock(io_mutex);
      if (err && !job.st->error) {
        job.st->error = err;
        job.st->error_component = job.component_index;
      }
      --job.st->pending;
      io_done.notify_all();
    }
  }
  /// Waits for every chunk write of `st`; returns the first error (0 if none).
  int wait_writes(Staging& st) {
    std::unique_lock lock(io_mutex);
    io_done.wait(lock, [&] { return st.pending == 0; });
    return st.error;
  }
  /// Stops the chunk writers (queued writes are dropped: only after a failure or with every
  /// block's writes waited for).
  void stop_io() {
    {
      std::lock_guard lock(io_mutex);
      io_stop = true;
    }
    io_cv.notify_all();
    for (std::thread& t : io_threads) t.join();
    io_threads.clear();
  }
  /// Rows [row + begin, row + end) of the block at `row` are final in `st`: counts them and
  /// queues the whole chunks of the block they complete.
  void rows_prepared(Staging& st, std::int64_t row, std::int64_t begin, std::int64_t end);

  ~Impl() {
    stop_io();
    if (direct_fd >= 0) ::close(direct_fd);
    if (plain_fd >= 0) ::close(plain_fd);
    if (committed) return;
    for (Handle& d : datasets) d.reset();
    generator_group.reset();
    file.reset();
    if (!temp_path.empty()) ::unlink(temp_path.c_str());
  }
};

Staging* Hdf5EnsembleWriter::Impl::find_or_acquire(std::int64_t row, std::int64_t rows) {
  std::lock_guard lock(staging_mutex);
  for (auto& st : staging)
    if (st->row == row) return st.get();
  Staging* st = nullptr;
  for (auto& s : staging)
    if (s->row < 0) st = s.get();
  if (!st) st = staging.emplace_back(std::make_unique<Staging>()).get();
  const std::int64_t last = std::min(row + rows, options.realizations) - 1;
  st->chunk0 = row / stage_rows;
  st->chunks = last / stage_rows - st->chunk0 + 1;
  const std::size_t need =
      options.components.size() * static_cast<std::size_t>(st->chunks) * stage_stride;
  if (need > st->capacity) {
    st->data.reset();
    // Transparent huge pages where offered (madvise mode): fewer page faults on first touch and
    // fewer pages for O_DIRECT to pin per write.
    constexpr std::size_t kHugePage = std::size_t{2} << 20;
    const std::size_t bytes = round_up(need * sizeof(float), kDirectAlign);
    void* p = bytes >= kHugePage ? std::aligned_alloc(kHugePage, round_up(bytes, kHugePage))
                                 : std::aligned_alloc(kDirectAlign, bytes);
    if (!p) throw std::bad_alloc();
    if (bytes >= kHugePage) ::madvise(p, round_up(bytes, kHugePage), MADV_HUGEPAGE);
    st->data.reset(static_cast<float*>(p));
    st->capacity = need;
  }
  st->prepared = 0;
  st->engine_filled = false;
  st->chunk_rows_prepared.assign(static_cast<std::size_t>(st->chunks), 0);
  st->chunk_queued.assign(static_cast<std::size_t>(st->chunks), 0);
  st->error = 0;
  st->row = row;
  return st;
}

void Hdf5EnsembleWriter::Impl::rows_prepared(Staging& st, std::int64_t row, std::int64_t begin,
                                             std::int64_t end) {
  if (direct_chunks) {
    const std::int64_t cr = static_cast<std::int64_t>(chunk[0]), R = options.realizations;
    const std::int64_t N = options.samples;
    std::vector<std::int64_t> ready;
    {
      std::lock_guard lock(chunk_mutex);
      for (std::int64_t k = (row + begin) / cr; k * cr < row + end; ++k) {
        const std::int64_t c0 = k * cr, c1 = std::min(c0 + cr, R);
        if (c0 < row) continue;  // begun in the previous block: through HDF5 in write_block
        const std::size_t i = static_cast<std::size_t>(k - st.chunk0);
        st.chunk_rows_prepared[i] += std::min(c1, row + end) - std::max(c0, row + begin);
        if (st.chunk_rows_prepared[i] == c1 - c0 && !st.chunk_queued[i]) {
          st.chunk_queued[i] = 1;
          ready.push_back(k);
        }
      }
    }
    for (const std::int64_t k : ready) {
      const std::int64_t c0 = k * cr, c1 = std::min(c0 + cr, R);
      for (std::size_t ci = 0; ci < options.components.size(); ++ci) {
        float* data = stage_row(st, ci, c0);
        // Rows past the dataset's end in its edge chunk: zeros, so the file's bytes are
        // deterministic.
        if (c1 - c0 < cr)
          std::memset(data + (c1 - c0) * N, 0,
                      static_cast<std::size_t>((cr - (c1 - c0)) * N) * sizeof(float));
        enqueue({&st, ci, k, data});
      }
    }
  }
  st.prepared += end - begin;
}

void Hdf5EnsembleWriter::Impl::transpose_into(Staging& st, const BatchView<float>& block,
                                              std::int64_t row, std::int64_t begin,
                                              std::int64_t end) {
  float* dst[16];
  for (std::size_t ci = 0; ci < options.components.size(); ++ci) {
    const float* src = block[options.components[ci]];
    for (std::int64_t r0 = begin; r0 < end; r0 += 16) {
      const std::int64_t rows = std::min<std::int64_t>(16, end - r0);
      for (std::int64_t i = 0; i < rows; ++i) dst[i] = stage_row(st, ci, row + r0 + i);
      copy_realizations_to_rows(src, block.ld, options.samples, r0, rows, dst);
    }
  }
}

int Hdf5EnsembleWriter::Impl::write_chunk(std::size_t component_index, std::int64_t chunk_index,
                                          const float* data) {
  const std::size_t bytes = chunk[0] * chunk[1] * sizeof(float);
  const std::uint64_t addr = chunk_address[component_index][static_cast<std::size_t>(chunk_index)];
  std::size_t head = 0;
  if (direct_fd >= 0 && direct_ok.load(std::memory_order_relaxed) && addr % kDirectAlign == 0) {
    head = bytes / kDirectAlign * kDirectAlign;
    const int err = head ? pwrite_all(direct_fd, data, head, addr) : 0;
    if (err == EINVAL) {
      direct_ok = false;  // this file system refuses the alignment after all: buffered from now on
      head = 0;
    } else if (err) {
      return err;
    }
  }
  return head < bytes ? pwrite_all(plain_fd, data + head / sizeof(float), bytes - head, addr + head)
                      : 0;
}

Hdf5EnsembleWriter::Hdf5EnsembleWriter(const Hdf5WriterOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.options = options;
  quiet_hdf5();
  const fs::path target(options.path);
  fs::path dir = target.parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    fail("directory '" + dir.string() + "' of '" + options.path + "' does not exist");
  if (fs::is_directory(target, ec)) fail("'" + options.path + "' is a directory");
  if (fs::exists(target, ec) && !options.force)
    fail("'" + options.path + "' exists (use --force to overwrite it)");
  std::string temp_name = ".";
  temp_name += target.filename().string();
  temp_name += ".tmp-";
  temp_name += std::to_string(::getpid());
  m.temp_path = (dir / temp_name).string();
  {
    // Created here first so that an unwritable directory reports errno, not an HDF5 stack.
    const int fd = ::open(m.temp_path.c_str(), O_CREAT | O_EXCL | O_WRONLY, 0644);
    if (fd < 0) {
      const int err = errno;
      m.temp_path.clear();  // not ours: never unlink it
      fail("cannot create a file in '" + dir.string() + "'", err);
    }
    ::close(fd);
  }
  // Chunks: whole rows (all samples of a realization) when a row fits the target; rows per chunk a
  // multiple of the engine's granule, so every block the engine writes covers whole chunks.
  const std::int64_t row_bytes = options.samples * static_cast<std::int64_t>(sizeof(float));
  const auto chunk_target = static_cast<std::int64_t>(options.chunk_mib * 1048576.0);
  const std::int64_t rm = std::max<std::int64_t>(options.row_multiple, 1);
  if (row_bytes <= chunk_target) {
    std::int64_t rows = chunk_target / row_bytes;
    rows = rows >= rm ? rows / rm * rm : rows;
    m.chunk[0] = static_cast<hsize_t>(
        std::clamp<std::int64_t>(rows, 1, std::max<std::int64_t>(options.realizations, 1)));
    m.chunk[1] = static_cast<hsize_t>(options.samples);
  } else {
    m.chunk[0] = 1;
    m.chunk[1] = static_cast<hsize_t>(std::max<std::int64_t>(chunk_target / 4, 1));
  }
  const std::size_t chunk_bytes = m.chunk[0] * m.chunk[1] * sizeof(float);
  const std::size_t chunks_across =
      (static_cast<std::size_t>(options.samples) + m.chunk[1] - 1) / m.chunk[1];
  // No rows at all (only statistics kept): empty contiguous datasets, which still carry the
  // attributes.
  const bool empty = options.realizations == 0;
  m.direct_chunks = !empty && options.compression == Compression::none &&
                    m.chunk[1] == static_cast<hsize_t>(options.samples);
  m.stage_rows = m.chunk[1] == static_cast<hsize_t>(options.samples)
                     ? static_cast<std::int64_t>(m.chunk[0])
                     : 1;
  m.stage_stride = static_cast<std::size_t>(m.stage_rows * options.samples);
  if (m.direct_chunks) m.stage_stride = round_up(chunk_bytes, kDirectAlign) / sizeof(float);

  // Chunks of the direct path start on kDirectAlign boundaries (metadata stays unaligned; the
  // gaps cost < 4 KiB per chunk).
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (m.direct_chunks)
    check(H5Pset_alignment(fapl.get(), std::min<hsize_t>(chunk_bytes, 65536), kDirectAlign),
          "cannot set the chunk alignment");
  m.file = checked(H5Fcreate(m.temp_path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), H5Fclose,
                   "cannot create HDF5 file '" + m.temp_path + "'");

  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  check(H5Pset_chunk(dcpl.get(), 2, m.chunk), "cannot set the chunk shape");
  check(H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_NEVER), "cannot set the fill time");
  // Every chunk gets its file space now (nothing is written: no fill), so its address is known
  // before the data arrives.
  if (m.direct_chunks)
    check(H5Pset_alloc_time(dcpl.get(), H5D_ALLOC_TIME_EARLY), "cannot set the allocation time");
  if (options.compression == Compression::deflate) {
    if (options.shuffle) check(H5Pset_shuffle(dcpl.get()), "cannot enable shuffle");
    check(H5Pset_deflate(dcpl.get(), static_cast<unsigned>(options.deflate_level)),
          "cannot enable deflate");
  }
  // A chunk cache holding the row of chunks being filled (plus one), so that a block that does not
  // end on a chunk boundary never makes HDF5 read back, re-filter and rewrite a partial chunk.
  Handle dapl(H5Pcreate(H5P_DATASET_ACCESS), H5Pclose);
  check(H5Pset_chunk_cache(dapl.get(), 10007, chunk_bytes * (chunks_across + 1), 1.0),
        "cannot size the chunk cache");
  const hsize_t dims[2] = {static_cast<hsize_t>(options.realizations),
                           static_cast<hsize_t>(options.samples)};
  Handle space(H5Screate_simple(2, dims, nullptr), H5Sclose);
  for (Component c : options.components) {
    const std::string name(component_name(c));
    m.datasets[static_cast<int>(c)] =
        checked(H5Dcreate2(m.file.get(), name.c_str(), H5T_IEEE_F32LE, space.get(), H5P_DEFAULT,
                           empty ? H5P_DEFAULT : dcpl.get(), empty ? H5P_DEFAULT : dapl.get()),
                H5Dclose, "cannot create dataset '" + name + "'");
  }
  if (m.direct_chunks) {
    const std::int64_t n_chunks =
        (options.realizations + static_cast<std::int64_t>(m.chunk[0]) - 1) /
        static_cast<std::int64_t>(m.chunk[0]);
    for (std::size_t ci = 0; ci < options.components.size() && m.direct_chunks; ++ci) {
      const hid_t ds = m.datasets[static_cast<int>(options.components[ci])].get();
      auto& table = m.chunk_address[ci];
      table.resize(static_cast<std::size_t>(n_chunks));
      for (std::int64_t k = 0; k < n_chunks; ++k) {
        const hsize_t offset[2] = {static_cast<hsize_t>(k) * m.chunk[0], 0};
        unsigned mask = 0;
        haddr_t addr = HADDR_UNDEF;
        hsize_t size = 0;
        if (H5Dget_chunk_info_by_coord(ds, offset, &mask, &addr, &size) < 0 || addr == HADDR_UNDEF ||
            size != chunk_bytes) {
          m.direct_chunks = false;  // not the layout expected: HDF5 writes the chunks itself
          break;
        }
        table[static_cast<std::size_t>(k)] = addr;
      }
    }
  }
  if (!m.direct_chunks) m.stage_stride = static_cast<std::size_t>(m.stage_rows * options.samples);
  if (m.direct_chunks) {
    m.plain_fd = ::open(m.temp_path.c_str(), O_WRONLY);
    if (m.plain_fd < 0) fail("cannot open '" + m.temp_path + "' for writing", errno);
    // tmpfs and some network file systems refuse O_DIRECT: buffered writes then.
    m.direct_fd = ::open(m.temp_path.c_str(), O_WRONLY | O_DIRECT);
    // The chunks' blocks allocated now (unwritten extents, no data written): every chunk write
    // is then an overwrite inside the file, which ext4 runs under a shared inode lock and
    // without waiting, instead of one extending write at a time. HDF5 truncates the file to its
    // end of allocation at close, which lies past the last chunk. Where the file system cannot
    // (EOPNOTSUPP) or the disk is full, the writes extend the file as before (and report ENOSPC).
    std::uint64_t end = 0;
    for (std::size_t ci = 0; ci < options.components.size(); ++ci)
      for (std::uint64_t a : m.chunk_address[ci]) end = std::max<std::uint64_t>(end, a + chunk_bytes);
    if (end > 0) (void)::fallocate(m.plain_fd, 0, 0, static_cast<off_t>(end));
  }
  m.generator_group = checked(
      H5Gcreate2(m.file.get(), "generator", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
      "cannot create group 'generator'");
  const std::int64_t version = ensemble_format_version;
  write_root_attributes({{"format", std::string(ensemble_format_name)},
                         {"format_version", version},
                         {"created_utc", utc_now()}});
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

void Hdf5EnsembleWriter::prepare_rows(std::int64_t row, std::int64_t begin, std::int64_t end,
                                      const BatchView<float>& block) {
  Impl& m = *impl_;
  if (row < 0 || begin < 0 || end <= begin || row + end > m.options.realizations ||
      block.n_samples != m.options.samples)
    return;  // write_block reports it
  Staging* st = m.find_or_acquire(row, std::max(block.n_realizations, end));
  // The engine copied the rows already (row_destination) in its moments pass.
  if (!st->engine_filled.load()) m.transpose_into(*st, block, row, begin, end);
  m.rows_prepared(*st, row, begin, end);
}

void Hdf5EnsembleWriter::prepare_granule(std::int64_t row, std::int64_t rows, std::int64_t begin,
                                         std::int64_t end, const BatchView<float>& granule) {
  Impl& m = *impl_;
  if (row < 0 || begin < 0 || end <= begin || end - begin > 16 || row + end > m.options.realizations ||
      granule.n_samples != m.options.samples)
    return;  // write_block reports it
  Staging* st = m.find_or_acquire(row, std::max(rows, end));
  if (!st->engine_filled.load()) {
    float* dst[16];
    for (std::size_t ci = 0; ci < m.options.components.size(); ++ci) {
      for (std::int64_t i = 0; i < end - begin; ++i) dst[i] = m.stage_row(*st, ci, row + begin + i);
      copy_realizations_to_rows(granule[m.options.components[ci]], granule.ld, m.options.samples, 0,
                                end - begin, dst);
    }
  }
  m.rows_prepared(*st, row, begin, end);
}

float* Hdf5EnsembleWriter::row_destination(std::int64_t row, std::int64_t rows, std::int64_t r,
                                           Component c) {
  Impl& m = *impl_;
  const auto it = std::find(m.options.components.begin(), m.options.components.end(), c);
  if (it == m.options.components.end() || row < 0 || r < 0 || row + r >= m.options.realizations)
    return nullptr;
  Staging* st = m.find_or_acquire(row, std::max(rows, r + 1));
  st->engine_filled = true;
  return m.stage_row(*st, static_cast<std::size_t>(it - m.options.components.begin()), row + r);
}

void Hdf5EnsembleWriter::write_block(std::int64_t row, std::int64_t count,
                                     const BatchView<float>& block) {
  Impl& m = *impl_;
  const std::int64_t N = m.options.samples;
  if (row < 0 || count < 1 || row + count > m.options.realizations || block.n_samples != N)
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

  const std::int64_t cr = static_cast<std::int64_t>(m.chunk[0]);
  const std::int64_t R = m.options.realizations;
  struct WholeChunk {
    std::size_t component_index;
    std::int64_t chunk_index;
    const float* data;
  };
  std::vector<WholeChunk> whole;
  for (std::size_t ci = 0; ci < m.options.components.size(); ++ci) {
    const Component c = m.options.components[ci];
    const hid_t ds = m.datasets[static_cast<int>(c)].get();
    auto failed = [&] {
      fail("writing realizations [" + std::to_string(row) + ", " + std::to_string(row + count) +
               ") of '" + std::string(component_name(c)) + "' to '" + m.temp_path + "' failed",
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
                   m.stage_row(*st, ci, r)) < 0)
        failed();
    };
    if (m.direct_chunks) {
      // Whole chunks (the last one of the dataset may stop at R) straight to their addresses,
      // after this loop; a chunk the block covers only in part goes through HDF5 now.
      for (std::int64_t k = row / cr; k * cr < row + count; ++k) {
        const std::int64_t c0 = k * cr, c1 = std::min((k + 1) * cr, R);
        if (c0 >= row && c1 <= row + count) {
          {
            std::lock_guard lock(m.chunk_mutex);
            if (st->chunk_queued[static_cast<std::size_t>(k - st->chunk0)]) continue;  // written early
          }
          float* data = m.stage_row(*st, ci, c0);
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
      continue;
    }
    // Filtered or column-split chunks: the staging rows are contiguous (stride = chunk), so
    // whole chunks of an unfiltered dataset still go by H5Dwrite_chunk and the rest by H5Dwrite
    // through the sized chunk cache.
    std::int64_t r = row;
    if (m.options.compression == Compression::none && m.chunk[1] == static_cast<hsize_t>(N)) {
      for (; r % cr == 0 && r + cr <= row + count; r += cr) {
        const hsize_t offset[2] = {static_cast<hsize_t>(r), 0};
        errno = 0;
        if (H5Dwrite_chunk(ds, H5P_DEFAULT, 0, offset,
                           static_cast<std::size_t>(cr * N) * sizeof(float),
                           m.stage_row(*st, ci, r)) < 0)
          failed();
      }
    }
    // Rows of one contiguous stretch of the staging buffer (its chunks follow each other
    // without gaps here).
    if (r < row + count) hdf5_rows(r, row + count);
  }
  // The whole chunks not written early, through the chunk writers (kIoStreams writes in flight:
  // one synchronous O_DIRECT stream leaves the device idle between requests), and the wait for
  // every chunk write of the block.
  for (const WholeChunk& w : whole) m.enqueue({st, w.component_index, w.chunk_index, w.data});
  if (m.direct_chunks)
    if (const int err = m.wait_writes(*st))
      fail("writing realizations [" + std::to_string(row) + ", " + std::to_string(row + count) +
               ") of '" + std::string(component_name(m.options.components[st->error_component])) +
               "' to '" + m.temp_path + "' failed",
           err);
  // Start the write-back of what went through the page cache without waiting for it (Linux
  // sync_file_range), so that the final fsync finds little left and the disk works while the
  // next blocks are generated, instead of all at the end. Direct chunk writes are on the device
  // already.
  if (m.options.fsync && (!m.direct_chunks || m.direct_fd < 0 || !m.direct_ok.load())) {
    void* handle = nullptr;
    if (m.direct_chunks)
      ::sync_file_range(m.plain_fd, 0, 0, SYNC_FILE_RANGE_WRITE);
    else if (H5Fget_vfd_handle(m.file.get(), H5P_DEFAULT, &handle) >= 0 && handle)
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
  if (m.options.fsync) fsync_path(m.temp_path, O_RDONLY);
  std::error_code ec;
  if (!m.options.force && fs::exists(m.options.path, ec))
    fail("'" + m.options.path + "' appeared during the run (use --force to overwrite it)");
  if (std::rename(m.temp_path.c_str(), m.options.path.c_str()) != 0)
    fail("cannot rename '" + m.temp_path + "' to '" + m.options.path + "'", errno);
  m.committed = true;
  if (m.options.fsync) {
    fs::path dir = fs::path(m.options.path).parent_path();
    fsync_path(dir.empty() ? "." : dir.string(), O_RDONLY | O_DIRECTORY);
  }
}

std::int64_t check_ensemble_file(const std::string& path) {
  quiet_hdf5();
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.valid()) throw Error(Errc::hdf5, path, "not an HDF5 file");
  auto bad = [&] { return Error(Errc::hdf5, path, "not a gustmc-ensemble file"); };
  if (H5Aexists(file.get(), "format") <= 0 || H5Aexists(file.get(), "format_version") <= 0)
    throw bad();
  Handle fa(H5Aopen(file.get(), "format", H5P_DEFAULT), H5Aclose);
  Handle t = h5::string_type();
  char* s = nullptr;
  if (H5Aread(fa.get(), t.get(), &s) < 0 || !s) throw bad();
  const std::string format = s;
  H5free_memory(s);
  if (format != ensemble_format_name) throw bad();
  Handle va(H5Aopen(file.get(), "format_version", H5P_DEFAULT), H5Aclose);
  std::int64_t version = 0;
  if (H5Aread(va.get(), H5T_NATIVE_INT64, &version) < 0) throw bad();
  if (version < 1 || version > ensemble_format_version)
    throw Error(Errc::hdf5, path,
                "format_version " + std::to_string(version) + " is newer than this gustmc reads (" +
                    std::to_string(ensemble_format_version) + ")");
  return version;
}

}  // namespace gustmc

// ---- the whole job ----------------------------------------------------------------------------
#include <future>

#include "gustmc/ensemble_config.hpp"
#include "gustmc/version.hpp"

namespace gustmc {

namespace {

/// The file's writer and the extras' sink on the same blocks; the file keeps the first `stored`
/// realizations.
class TeeSink final : public BlockSink {
 public:
  TeeSink(Hdf5EnsembleWriter& file, std::int64_t stored, BlockSink* also)
      : file_(file), stored_(stored), also_(also) {}
  void prepare_rows(std::int64_t row, std::int64_t begin, std::int64_t end,
                    const BatchView<float>& block) override {
    const std::int64_t kept_end = std::min(end, stored_ - row);
    if (kept_end > begin) file_.prepare_rows(row, begin, kept_end, block);
    if (also_) also_->prepare_rows(row, begin, end, block);
  }
  float* row_destination(std::int64_t row, std::int64_t rows, std::int64_t r, Component c) override {
    return row + r < stored_ ? file_.row_destination(row, std::min(rows, stored_ - row), r, c)
                             : nullptr;
  }
  void prepare_granule(std::int64_t row, std::int64_t rows, std::int64_t begin, std::int64_t end,
                       const BatchView<float>& granule) override {
    const std::int64_t kept_end = std::min(end, stored_ - row);
    if (kept_end > begin)
      file_.prepare_granule(row, std::min(rows, stored_ - row), begin, kept_end, granule);
    if (also_) also_->prepare_granule(row, rows, begin, end, granule);
  }
  void prepare_components(std::int64_t row, std::int64_t rows, std::int64_t begin,
                          std::int64_t end, const BatchView<float>& granule,
                          const std::vector<Component>& group) override {
    if (also_) also_->prepare_components(row, rows, begin, end, granule, group);
  }
  bool takes_pieces(std::int64_t row, std::int64_t begin, std::int64_t end,
                    std::int64_t n_samples) const override {
    return row + begin >= stored_ && also_ && also_->takes_pieces(row, begin, end, n_samples);
  }
  void prepare_piece(std::int64_t row, std::int64_t rows, std::int64_t begin, std::int64_t end,
                     const BatchView<float>& piece, const std::vector<Component>& group,
                     std::int64_t n0, const BatchView<float>* prev) override {
    also_->prepare_piece(row, rows, begin, end, piece, group, n0, prev);
  }
  bool provides_realization_sums(Component c) const override {
    return also_ && also_->provides_realization_sums(c);
  }
  void realization_sums(std::int64_t row, std::int64_t begin, std::int64_t end, Component c,
                        double* sum1, double* sum2) override {
    also_->realization_sums(row, begin, end, c, sum1, sum2);
  }
  bool reads_block() const override {
    return file_.reads_block() || (also_ && also_->reads_block());
  }
  void write_block(std::int64_t row, std::int64_t count, const BatchView<float>& block) override {
    if (row < stored_) file_.write_block(row, std::min(count, stored_ - row), block);
    if (also_) also_->write_block(row, count, block);
  }

 private:
  Hdf5EnsembleWriter& file_;
  std::int64_t stored_;
  BlockSink* also_;
};

}  // namespace

EnsembleWriteSummary write_ensemble_hdf5(const RunConfig& config,
                                         const EnsembleGenerator& generator,
                                         const std::atomic<bool>* cancel,
                                         std::function<void(std::int64_t, std::int64_t)> progress,
                                         const EnsembleWriteExtras& extras) {
  const std::int64_t stored =
      extras.stored_realizations < 0 ? config.realizations
                                     : std::min(extras.stored_realizations, config.realizations);
  const auto t_setup = std::chrono::steady_clock::now();
  Hdf5WriterOptions wo;
  wo.path = config.output.path;
  wo.components = generator.components();
  wo.realizations = stored;
  wo.samples = generator.samples();
  wo.chunk_mib = config.output.chunk_mib;
  wo.compression = config.output.compression;
  wo.deflate_level = config.output.deflate_level;
  wo.shuffle = config.output.shuffle;
  wo.fsync = config.output.fsync;
  wo.force = config.output.force;
  wo.row_multiple = realization_granule(generator);
  Hdf5EnsembleWriter writer(wo);

  const TurbulenceParameters& tp = config.parameters;
  std::string comps;
  for (Component c : wo.components) {
    if (!comps.empty()) comps += ',';
    comps += component_name(c);
  }
  writer.write_root_attributes({
      {"gustmc_version", std::string(version_string)},
      {"git_commit", std::string(git_commit)},
      {"components", comps},
      {"samples", generator.samples()},
      {"realizations", stored},  // rows of the datasets
      {"run_realizations", config.realizations},  // realizations generated (and analysed)
      {"first_realization", static_cast<std::int64_t>(config.first_realization)},
      {"seed", static_cast<std::int64_t>(config.seed)},
      {"dx_ft", generator.dx_ft()},
      {"dt_s", generator.dx_ft() / tp.airspeed_fps},
      {"method", generator.method()},
      {"backend", generator.backend()},
      {"model", std::string(model_name(tp.model))},
      {"spec", std::string(spec_name(tp.spec))},
      {"regime", std::string(regime_name(tp.regime))},
      {"altitude_ft", tp.altitude_ft},
      {"airspeed_fps", tp.airspeed_fps},
      {"wingspan_ft", tp.wingspan_ft},
      {"sigma_u_fps", tp.sigma_u_fps},
      {"sigma_v_fps", tp.sigma_v_fps},
      {"sigma_w_fps", tp.sigma_w_fps},
      {"L_u_ft", tp.L_u_ft},
      {"L_v_ft", tp.L_v_ft},
      {"L_w_ft", tp.L_w_ft},
      {"vk_a_over_L", von_karman_a_over_L(tp.vk_constant)},
      {"layout", std::string("one float32 dataset per component, [realization][sample]; sample n "
                             "is at x = n dx_ft along the path; realization i of the file is "
                             "realization first_realization + i of the ensemble")},
  });
  writer.write_root_attributes(config.inputs);
  writer.write_generator_attributes(generator.attributes());

  const std::int64_t block = config.block_realizations > 0
                                 ? config.block_realizations
                                 : auto_block_realizations(generator, writer.chunk_rows(),
                                                           config.threads);
  EnsembleRunOptions ro;
  ro.seed = config.seed;
  ro.first_realization = config.first_realization;
  ro.realizations = config.realizations;
  ro.block_realizations = block;
  ro.threads = config.threads;
  ro.cancel = cancel;
  ro.progress = std::move(progress);
  EnsembleWriteSummary out;
  out.setup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_setup).count();
  // The targets integrate each component's spectrum (tens of ms each): computed beside the run
  // instead of after it, where they would be a serial tail.
  auto targets = std::async(std::launch::async, [&config, comps = wo.components] {
    std::vector<double> t;
    for (Component c : comps) t.push_back(target_sigma(config, c));
    return t;
  });
  if (extras.before_run) extras.before_run(writer.file_id());
  TeeSink tee(writer, stored, extras.also);
  try {
    out.stats = run_ensemble(generator, ro, tee);
  } catch (...) {
    targets.wait();
    throw;
  }
  const auto t_finish = std::chrono::steady_clock::now();
  const std::vector<double> sigma_targets = targets.get();

  for (const ComponentMoments& m : out.stats.moments) {
    const auto it = std::find(wo.components.begin(), wo.components.end(), m.component);
    const double target = sigma_targets[static_cast<std::size_t>(it - wo.components.begin())];
    out.sigma_target.push_back(target);
    writer.write_component_attributes(
        m.component, {{"units", std::string(component_unit(m.component))},
                      {"sigma_target", target},
                      {"sigma_hat", m.rms()},
                      {"mean_hat", m.mean()}});
  }
  writer.write_root_attributes({{"block_realizations", out.stats.block_realizations},
                                {"chunk_rows", writer.chunk_rows()},
                                {"chunk_columns", writer.chunk_columns()}});
  out.chunk_rows = writer.chunk_rows();
  out.chunk_columns = writer.chunk_columns();
  if (extras.before_commit) extras.before_commit(writer.file_id());
  writer.commit();
  out.finish_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_finish).count();
  out.path = config.output.path;
  std::error_code ec;
  out.file_bytes = std::filesystem::file_size(out.path, ec);
  return out;
}

}  // namespace gustmc
