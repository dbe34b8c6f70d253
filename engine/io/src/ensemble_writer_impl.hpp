// The ensemble writer's internals, shared by its file set-up (ensemble_writer.cpp) and its chunk
// staging and I/O (chunk_staging.cpp): the per-block staging buffers in the file's chunk layout and
// the chunk writer threads.
#pragma once
#include "gustmc/ensemble_file.hpp"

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

#include "gustmc/ensemble_buffer.hpp"
#include "gustmc/error.hpp"
#include "hdf5_support.hpp"
#include "output_target.hpp"

namespace gustmc {
namespace io_detail {

namespace fs = std::filesystem;

using h5::Handle;

// The shared helpers (hdf5_support.hpp), every failure naming output.path.
[[noreturn]] inline void fail(const std::string& what, int saved_errno = 0) {
  h5::fail("output.path", what, saved_errno);
}
inline Handle checked(hid_t id, Handle::Closer close, const std::string& what) {
  return h5::checked(id, close, "output.path", what);
}
inline void check(herr_t rc, const std::string& what) { h5::check(rc, "output.path", what); }
inline void write_attribute(hid_t obj, const Attribute& a, bool vectors_as_datasets) {
  h5::write_attribute(obj, a, vectors_as_datasets, kMaxVectorAttribute, "output.path");
}
inline void quiet_hdf5() { h5::quiet(); }

inline std::string utc_now() {
  char buf[32];
  std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

inline void fsync_path(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0) fail("cannot open '" + path + "' to sync it", errno);
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0 && err != EINVAL) fail("fsync of '" + path + "' failed", err);
}

/// O_DIRECT needs the buffer, the file offset and the length aligned to the device's logical
/// block; 4096 covers every current device (and the page size of the buffers).
inline constexpr std::size_t kDirectAlign = 4096;
/// Chunk writes in flight per block. With the chunks' extents allocated up front (fallocate) the
/// writes are non-extending and run concurrently, so several streams keep the device busy; while
/// every core generates, the deeper queue also hides the writer threads' wake-up latency (the raw
/// disk rates of 1, 2 and 4 streams: bench_ensemble, docs/performance.md).
inline constexpr std::size_t kIoStreams = 4;

inline std::size_t round_up(std::size_t n, std::size_t m) { return (n + m - 1) / m * m; }

/// pwrite of all `bytes` (a short write is continued). Returns 0 or the errno of the failure.
inline int pwrite_all(int fd, const void* data, std::size_t bytes, std::uint64_t offset) {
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

}  // namespace io_detail

using namespace io_detail;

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
  std::atomic<std::int64_t> prepared{0};  ///< rows final (prepare_granule called on them)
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
  std::unique_ptr<TemporaryOutput> output;  ///< removes the temporary file unless committed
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

  std::size_t chunk_bytes() const noexcept { return chunk[0] * chunk[1] * sizeof(float); }
  bool empty() const noexcept { return options.realizations == 0; }
  // The file's set-up, in order (the constructor).
  void create_temporary_file();
  void choose_chunk_shape();
  void create_file_and_datasets();
  void locate_direct_chunks();
  void open_direct_streams();
  // One block's writes (write_block).
  struct WholeChunk {
    std::size_t component_index;
    std::int64_t chunk_index;
    const float* data;
  };
  void write_component(Staging& st, std::size_t ci, std::int64_t row, std::int64_t count,
                       std::vector<WholeChunk>& whole);
  void finish_block(Staging& st, std::int64_t row, std::int64_t count,
                    const std::vector<WholeChunk>& whole);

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
  // prepare_granule (a chunk goes as soon as its rows are final, while the rest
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
    file.reset();  // closed before `output` removes the temporary file
  }
};

}  // namespace gustmc
