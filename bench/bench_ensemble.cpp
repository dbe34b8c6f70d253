// End-to-end `gustmc run` throughput against its two bounds, measured in the same run: the kernel
// alone (generate_parallel into a buffer, no I/O) and the raw disk (the same bytes as the
// datasets, fsync'd, both buffered write() of 8 MiB blocks and O_DIRECT pwrite() of 4 MiB blocks
// from two threads; the faster of the two is the disk bound). The job is the built-in default (von Karman,
// 5,000 ft, 500 ft/s, moderate, u v w p q r, 25,000 samples of 4 ft, sos-rotation) and the same
// job with sos-reinsch and with dryden-exact (Dryden model, rates by filter): at full size (1000
// realizations, 600 MB of samples) and smaller, and with deflate (level 1, with and without
// shuffle) for the cost of compression. The raw disk is measured right before and right after
// each uncompressed pass (their mean is the reference), because this VM's disk drifts between
// runs. items_per_second = realizations per second; every MB/s counter is 10^6 bytes of samples
// (R x N x C x 4) per second. Files go to $GUSTMC_BENCH_DIR (default: the system temp dir) and
// are removed.
//
// Counters of BM_EndToEnd: e2e_MBps, kernel_MBps (generate_parallel of 128 realizations, all
// threads, after each pass), disk_MBps = max(disk_buffered_MBps, disk_direct_MBps),
// bound_MBps = min(kernel, disk) with disk_bound = 1 when the disk is the smaller, and the ratios
// e2e_over_disk, e2e_over_kernel, e2e_over_bound (the target: >= 0.8). writer_busy is the
// fraction of the run the writer thread spent in write_block; compression_ratio is samples bytes
// over file bytes.
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "bench_support.hpp"
#include "gustmc/ensemble.hpp"
#include "gustmc/ensemble_config.hpp"
#include "gustmc/hdf5_output.hpp"
#include "gustmc/run_config.hpp"

namespace {

using namespace gustmc;

std::string bench_dir() {
  const char* d = std::getenv("GUSTMC_BENCH_DIR");
  return d ? d : std::filesystem::temp_directory_path().string();
}

struct Method {
  const char* label;
  std::vector<std::pair<const char*, const char*>> sets;
};
const Method kMethods[] = {
    {"sos-rotation", {}},  // the built-in default
    {"sos-reinsch", {{"generator.method", "sos-reinsch"}}},
    {"dryden-exact",
     {{"generator.method", "dryden-exact"},
      {"turbulence.model", "dryden"},
      {"generator.rate_method", "filter"}}},
};

const char* kCompression[] = {"none", "deflate", "deflate+shuffle"};

RunConfig job(std::int64_t realizations, int method, int compression = 0) {
  RunSettings s;
  s.set("run.realizations", realizations);
  s.set("output.path", bench_dir() + "/gustmc_bench_ensemble.h5");
  s.set("output.compression", std::string(compression ? "deflate" : "none"));
  if (compression == 2) s.set("output.shuffle", true);
  for (auto [key, value] : kMethods[method].sets) s.set(key, std::string(value));
  RunConfig c = resolve_run_config(s);
  c.output.force = true;
  return c;
}

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// write() of `bytes` in 8 MiB blocks through the page cache, or O_DIRECT pwrite() of 4 MiB
/// blocks (rounded up to whole blocks) from two threads, as the writer keeps two chunk writes in
/// flight; then fsync: the disk's rate for this file size [B/s].
double raw_disk_rate(std::uint64_t bytes, bool direct) {
  const std::string path = bench_dir() + "/gustmc_bench_raw.bin";
  const std::size_t block = direct ? std::size_t{4} << 20 : std::size_t{8} << 20;
  const std::uint64_t blocks = (bytes + block - 1) / block;
  void* p = std::aligned_alloc(4096, block);
  std::memset(p, 1, block);
  const double t0 = now_s();
  int fd = ::open(path.c_str(), O_CREAT | O_TRUNC | O_WRONLY | (direct ? O_DIRECT : 0), 0644);
  if (fd < 0 && direct) fd = ::open(path.c_str(), O_CREAT | O_TRUNC | O_WRONLY, 0644);
  if (direct) {
    auto stream = [&](std::uint64_t first) {
      for (std::uint64_t i = first; i < blocks; i += 2)
        if (::pwrite(fd, p, block, static_cast<off_t>(i * block)) < 0) break;
    };
    std::thread other(stream, 1);
    stream(0);
    other.join();
  } else {
    for (std::uint64_t i = 0; i < blocks; ++i)
      if (::write(fd, p, block) < 0) break;
  }
  ::fsync(fd);
  ::close(fd);
  const double dt = now_s() - t0;
  ::unlink(path.c_str());
  std::free(p);
  return static_cast<double>(blocks * block) / dt;
}

/// Kernel only: the job's generator into one buffer of 128 realizations, all threads.
void BM_KernelOnly(benchmark::State& state) {
  const std::int64_t R = 128;
  const RunConfig c = job(R, static_cast<int>(state.range(0)));
  const auto gen = make_generator(c);
  EnsembleBuffer buf(*gen, R);
  generate_parallel(*gen, c.seed, 0, R, buf.view());  // first touch of its pages: not timed
  std::uint64_t first = 0;
  for (auto _ : state) {
    generate_parallel(*gen, c.seed, first, R, buf.view());
    first += static_cast<std::uint64_t>(R);
    benchmark::DoNotOptimize(buf.view()[gen->components()[0]][0]);
  }
  const auto row_bytes = static_cast<std::int64_t>(gen->samples() * gen->components().size() * 4);
  state.SetLabel(kMethods[state.range(0)].label);
  state.SetItemsProcessed(state.iterations() * R);
  state.SetBytesProcessed(state.iterations() * R * row_bytes);
}
BENCHMARK(BM_KernelOnly)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();

/// The whole job (HDF5, fsync, rename), with the kernel-only and raw-disk rates of the same run
/// as counters. Args: realizations, compression (0 none, 1 deflate, 2 deflate + shuffle), method.
void BM_EndToEnd(benchmark::State& state) {
  const std::int64_t R = state.range(0);
  const int compression = static_cast<int>(state.range(1));
  const int method = static_cast<int>(state.range(2));
  const RunConfig c = job(R, method, compression);
  const auto gen = make_generator(c);
  const auto row_bytes = static_cast<std::uint64_t>(gen->samples()) * gen->components().size() * 4;
  const std::uint64_t bytes = static_cast<std::uint64_t>(R) * row_bytes;
  double e2e_s = 0, kernel_s = 0, writer_s = 0, buffered_Bps = 0, direct_Bps = 0;
  std::uint64_t file_bytes = 0;
  int disk_samples = 0;
  EnsembleBuffer kbuf(*gen, 128);
  generate_parallel(*gen, c.seed, 0, 128, kbuf.view());  // first touch of its pages: not timed
  for (auto _ : state) {
    if (!compression) {
      state.PauseTiming();
      buffered_Bps += raw_disk_rate(bytes, false);
      direct_Bps += raw_disk_rate(bytes, true);
      ++disk_samples;
      state.ResumeTiming();
    }
    const double t0 = now_s();
    const EnsembleWriteSummary s = write_ensemble_hdf5(c, *gen);
    e2e_s += now_s() - t0;
    state.PauseTiming();
    file_bytes = s.file_bytes;
    writer_s += s.stats.write_s;
    {
      const double k0 = now_s();
      generate_parallel(*gen, c.seed, 0, 128, kbuf.view());
      kernel_s += now_s() - k0;
    }
    std::filesystem::remove(c.output.path);
    if (!compression) {
      buffered_Bps += raw_disk_rate(bytes, false);
      direct_Bps += raw_disk_rate(bytes, true);
      ++disk_samples;
    }
    state.ResumeTiming();
  }
  const double it = static_cast<double>(state.iterations());
  const double e2e_MBps = it * static_cast<double>(bytes) / e2e_s / 1e6;
  const double kernel_MBps = it * 128.0 * static_cast<double>(row_bytes) / kernel_s / 1e6;
  state.SetLabel(std::string(kMethods[method].label) + " " + kCompression[compression]);
  state.SetItemsProcessed(state.iterations() * R);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes));
  state.counters["e2e_MBps"] = e2e_MBps;
  state.counters["kernel_MBps"] = kernel_MBps;
  state.counters["e2e_over_kernel"] = e2e_MBps / kernel_MBps;
  state.counters["writer_busy"] = writer_s / e2e_s;
  state.counters["compression_ratio"] = static_cast<double>(bytes) / static_cast<double>(file_bytes);
  if (!compression) {
    const double buffered = buffered_Bps / disk_samples / 1e6, direct = direct_Bps / disk_samples / 1e6;
    const double disk = std::max(buffered, direct), bound = std::min(disk, kernel_MBps);
    state.counters["disk_buffered_MBps"] = buffered;
    state.counters["disk_direct_MBps"] = direct;
    state.counters["disk_MBps"] = disk;
    state.counters["bound_MBps"] = bound;
    state.counters["disk_bound"] = disk < kernel_MBps ? 1 : 0;
    state.counters["e2e_over_disk"] = e2e_MBps / disk;
    state.counters["e2e_over_bound"] = e2e_MBps / bound;
  }
}
BENCHMARK(BM_EndToEnd)
    ->Args({1000, 0, 0})  // the default job at full size, uncompressed (the default): 600 MB
    ->Args({1000, 0, 1})  // the same with sos-reinsch
    ->Args({1000, 0, 2})  // the same with dryden-exact
    ->Args({256, 0, 0})   // the default job, 154 MB: pipeline fill and drain weigh more
    ->Args({32, 1, 0})    // deflate level 1: the cost of compression
    ->Args({32, 2, 0})    // deflate level 1 + shuffle
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(2);

}  // namespace
