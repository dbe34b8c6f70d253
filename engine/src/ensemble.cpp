#include "gustmc/ensemble.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <mutex>
#include <new>
#include <numeric>
#include <thread>
#include <time.h>

#include "gustmc/error.hpp"
#include "gustmc/kernels/cpu_arch.hpp"
#include "gustmc/kernels/realization_rows.hpp"

namespace gustmc {
namespace {

constexpr std::int64_t kAlignFloats = 16;  // 64 bytes: a zmm register, a cache line

std::int64_t round_up(std::int64_t n, std::int64_t m) { return (n + m - 1) / m * m; }

int resolve_threads(int threads) { return threads > 0 ? threads : omp_get_max_threads(); }

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// CPU time of the calling thread [s]: what a piece of work costs whatever else shares the core.
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// sum1[r] = sum over n of x[n][r], sum2[r] = sum of x^2 (float64, in sample order) for
/// r in [r0, r1) (a granule, just generated).
void realization_moments(const float* x, std::int64_t ld, std::int64_t n_samples, std::int64_t r0,
                         std::int64_t r1, double* sum1, double* sum2) {
  kernels::realization_sums(kernels::default_cpu_arch(), x, ld, n_samples, r0, r1, sum1, sum2);
}

/// The moments of realizations [r0, r1) of component c and, for those the sink gives a
/// destination, their rows, in one pass over the data where the CPU allows it.
void moments_and_rows(BlockSink& sink, std::int64_t row, const BatchView<float>& view, Component c,
                      std::int64_t r0, std::int64_t r1, double* sum1, double* sum2) {
  const float* x = view[c];
  const std::int64_t N = view.n_samples;
  thread_local std::vector<float> scratch;  // rows nobody wants (padding, not stored)
  for (std::int64_t q0 = r0; q0 < r1; q0 += 16) {
    const std::int64_t q1 = std::min(r1, q0 + 16);
    float* dst[16];
    bool any = false;
    for (std::int64_t j = 0; j < 16; ++j) {
      dst[j] = q0 + j < q1 ? sink.row_destination(row, view.n_realizations, q0 + j, c) : nullptr;
      any |= dst[j] != nullptr;
    }
    if (!any) {
      realization_moments(x, view.ld, N, q0, q1, sum1, sum2);
      continue;
    }
    if (q0 + 16 <= view.ld) {  // the whole group is readable: one fused pass
      if (scratch.size() < static_cast<std::size_t>(N)) scratch.resize(static_cast<std::size_t>(N));
      for (float*& d : dst)
        if (!d) d = scratch.data();
      double m1[16], m2[16];
      kernels::realization_sums_rows16(kernels::default_cpu_arch(), x + q0, view.ld, N, dst, m1, m2);
      std::copy(m1, m1 + (q1 - q0), sum1 + q0);
      std::copy(m2, m2 + (q1 - q0), sum2 + q0);
      continue;
    }
    realization_moments(x, view.ld, N, q0, q1, sum1, sum2);
    for (std::int64_t j = 0; j < q1 - q0; ++j)
      if (dst[j])
        kernels::realization_rows(kernels::default_cpu_arch(), x, view.ld, N, q0 + j, 1, &dst[j]);
  }
}

}  // namespace

void copy_realizations_to_rows(const float* src, std::int64_t ld, std::int64_t n_samples,
                               std::int64_t r0, std::int64_t rows, float* const* dst) {
  kernels::realization_rows(kernels::default_cpu_arch(), src, ld, n_samples, r0, rows, dst);
}

void EnsembleBuffer::Free::operator()(float* p) const noexcept { std::free(p); }

EnsembleBuffer::EnsembleBuffer(const EnsembleGenerator& generator, std::int64_t realizations)
    : EnsembleBuffer(generator.components(), generator.samples(), realizations,
                     generator.lane_multiple()) {}

EnsembleBuffer::EnsembleBuffer(std::vector<Component> components, std::int64_t samples,
                               std::int64_t realizations, int lane_multiple) {
  require(realizations >= 1, "realizations", static_cast<double>(realizations), "[1, inf)");
  require(samples >= 1, "samples", static_cast<double>(samples), "[1, inf)");
  const std::int64_t granule = std::lcm<std::int64_t>(std::max(lane_multiple, 1), kAlignFloats);
  capacity_ = round_up(realizations, granule);
  const std::size_t per_component = static_cast<std::size_t>(capacity_ * samples);
  bytes_ = per_component * components.size() * sizeof(float);
  void* p = std::aligned_alloc(64, std::max<std::size_t>(bytes_, 64));
  if (!p) throw std::bad_alloc();
  storage_.reset(static_cast<float*>(p));
  view_.n_samples = samples;
  view_.n_realizations = realizations;
  view_.ld = capacity_;
  for (std::size_t i = 0; i < components.size(); ++i)
    view_.component[static_cast<int>(components[i])] = storage_.get() + i * per_component;
}

std::int64_t realization_granule(const EnsembleGenerator& generator) {
  return std::lcm<std::int64_t>(std::max(generator.lane_multiple(), 1), kAlignFloats);
}

void generate_parallel(const EnsembleGenerator& generator, std::uint64_t seed,
                       std::uint64_t first_realization, std::int64_t count,
                       const BatchView<float>& out, int threads) {
  const std::int64_t g = realization_granule(generator);
  const std::int64_t granules = (count + g - 1) / g;
  if (out.ld < granules * g || out.ld % g != 0)
    throw Error(Errc::invalid_input, "ld",
                std::to_string(out.ld) + " is not a multiple of " + std::to_string(g) +
                    " holding " + std::to_string(count) + " realizations");
  const int T = static_cast<int>(std::min<std::int64_t>(resolve_threads(threads), granules));
  std::exception_ptr failure;
  // A static, even split of granules: every realization costs the same for these generators.
#pragma omp parallel num_threads(T)
  {
    const std::int64_t t = omp_get_thread_num(), nt = omp_get_num_threads();
    const std::int64_t g0 = granules * t / nt, g1 = granules * (t + 1) / nt;
    if (g1 > g0) {
      BatchView<float> sub = out;
      const std::int64_t r0 = g0 * g;
      for (auto& p : sub.component)
        if (p) p += r0;
      sub.n_realizations = (g1 - g0) * g;
      try {
        generator.generate(seed, first_realization + static_cast<std::uint64_t>(r0),
                           sub.n_realizations, sub);
      } catch (...) {
#pragma omp critical(gustmc_generate_failure)
        failure = std::current_exception();
      }
    }
  }
  if (failure) std::rethrow_exception(failure);
}

std::int64_t auto_block_realizations(const EnsembleGenerator& generator, std::int64_t chunk_rows,
                                     int threads, std::size_t target_bytes) {
  const std::int64_t g = realization_granule(generator);
  const std::int64_t row_bytes = generator.samples() *
                                 static_cast<std::int64_t>(generator.components().size() * sizeof(float));
  const std::int64_t min_rows = std::max<std::int64_t>(
      2 * resolve_threads(threads) * g,
      static_cast<std::int64_t>(target_bytes) / std::max<std::int64_t>(row_bytes, 1));
  chunk_rows = std::max<std::int64_t>(chunk_rows, 1);
  return std::max<std::int64_t>(1, (min_rows + chunk_rows - 1) / chunk_rows) * chunk_rows;
}

EnsembleRunStats run_ensemble(const EnsembleGenerator& generator, const EnsembleRunOptions& options,
                              BlockSink& sink) {
  const auto t_start = std::chrono::steady_clock::now();
  require(options.realizations >= 1, "run.realizations", static_cast<double>(options.realizations),
          "[1, inf)");
  const std::int64_t total = options.realizations;
  std::int64_t block = options.block_realizations > 0
                           ? options.block_realizations
                           : auto_block_realizations(generator, 1, options.threads);
  block = std::min(block, total);
  const int threads = resolve_threads(options.threads);
  const std::int64_t g = realization_granule(generator);

  EnsembleRunStats stats;
  stats.block_realizations = block;
  for (Component c : generator.components()) stats.moments.push_back({c});
  const std::size_t C = stats.moments.size();

  EnsembleBuffer buffers[2] = {EnsembleBuffer(generator, block), EnsembleBuffer(generator, block)};
  stats.buffer_bytes = buffers[0].bytes() + buffers[1].bytes();
  // Per-realization sums [component][realization] of the block being generated: each is summed
  // in sample order by the thread that generated the realization, and the block's sums are added
  // to the totals in realization order, so the moments depend only on the data.
  std::vector<double> s1(C * static_cast<std::size_t>(block)), s2(s1.size());

  // Hand-off: the calling thread's team fills buffer b % 2 and queues it; the writer drains in
  // order.
  struct Job {
    int buffer;
    std::int64_t row, count;
  };
  std::mutex mutex;
  std::condition_variable cv;
  bool busy[2] = {false, false};
  std::vector<Job> queue;
  bool done = false, stop = false;
  std::exception_ptr writer_failure;
  std::atomic<std::int64_t> written{0};
  double write_s = 0;

  std::thread writer([&] {
    for (;;) {
      Job job;
      {
        std::unique_lock lock(mutex);
        cv.wait(lock, [&] { return !queue.empty() || done || stop; });
        if (stop || queue.empty()) return;
        job = queue.front();
        queue.erase(queue.begin());
      }
      try {
        const auto t0 = std::chrono::steady_clock::now();
        sink.write_block(job.row, job.count, buffers[job.buffer].view());
        write_s += seconds_since(t0);
        written += job.count;
      } catch (...) {
        std::lock_guard lock(mutex);
        writer_failure = std::current_exception();
        stop = true;
        cv.notify_all();
        return;
      }
      std::lock_guard lock(mutex);
      busy[job.buffer] = false;
      cv.notify_all();
    }
  });

  std::exception_ptr failure;
  std::atomic<bool> cancelled{false};
  try {
    for (std::int64_t row = 0, b = 0; row < total; row += block, ++b) {
      const int idx = static_cast<int>(b % 2);
      {
        const auto t0 = std::chrono::steady_clock::now();
        std::unique_lock lock(mutex);
        cv.wait(lock, [&] { return !busy[idx] || stop; });
        stats.wait_s += seconds_since(t0);
        if (stop) break;
      }
      if (options.cancel && options.cancel->load()) {
        cancelled = true;
        break;
      }
      const std::int64_t count = std::min(block, total - row);
      const std::int64_t granules = (count + g - 1) / g;
      const BatchView<float> view = buffers[idx].view();
      const std::uint64_t first = options.first_realization + static_cast<std::uint64_t>(row);
      const auto t0 = std::chrono::steady_clock::now();
      std::exception_ptr block_failure;
      std::atomic<bool> failed{false};
      double kernel_s = 0, moments_s = 0, prepare_s = 0;
      // One team per block, one granule per work item: the dynamic schedule balances threads
      // that the writer or the kernel's page-cache work slows down, and a cancel request is
      // honoured within a granule. Nested parallel regions inside generate() run serially.
#pragma omp parallel for schedule(dynamic, 1) num_threads(static_cast<int>(std::min<std::int64_t>(threads, granules))) \
    reduction(+ : kernel_s, moments_s, prepare_s)
      for (std::int64_t j = 0; j < granules; ++j) {
        if (failed.load(std::memory_order_relaxed) || cancelled.load(std::memory_order_relaxed))
          continue;
        if (options.cancel && options.cancel->load()) {
          cancelled = true;
          continue;
        }
        try {
          const std::int64_t r0 = j * g, r1 = std::min(count, r0 + g);
          BatchView<float> sub = view;
          for (auto& p : sub.component)
            if (p) p += r0;
          sub.n_realizations = g;
          const double t0 = thread_cpu_s();
          generator.generate(options.seed, first + static_cast<std::uint64_t>(r0), g, sub);
          const double t1 = thread_cpu_s();
          for (std::size_t c = 0; c < C; ++c)
            moments_and_rows(sink, row, view, stats.moments[c].component, r0, r1,
                             s1.data() + c * static_cast<std::size_t>(block),
                             s2.data() + c * static_cast<std::size_t>(block));
          const double t2 = thread_cpu_s();
          sink.prepare_rows(row, r0, r1, view);
          kernel_s += t1 - t0;
          moments_s += t2 - t1;
          prepare_s += thread_cpu_s() - t2;
        } catch (...) {
#pragma omp critical(gustmc_run_failure)
          if (!block_failure) block_failure = std::current_exception();
          failed = true;
        }
      }
      if (block_failure) std::rethrow_exception(block_failure);
      if (cancelled) break;
      for (std::size_t c = 0; c < C; ++c) {
        ComponentMoments& m = stats.moments[c];
        const double* a1 = s1.data() + c * static_cast<std::size_t>(block);
        const double* a2 = s2.data() + c * static_cast<std::size_t>(block);
        for (std::int64_t r = 0; r < count; ++r) {
          m.sum += a1[r];
          m.sum_squares += a2[r];
        }
        m.count += count * view.n_samples;
      }
      stats.generate_s += seconds_since(t0);
      stats.kernel_cpu_s += kernel_s;
      stats.moments_s += moments_s;
      stats.prepare_s += prepare_s;
      {
        std::lock_guard lock(mutex);
        busy[idx] = true;
        queue.push_back({idx, row, count});
      }
      cv.notify_all();
      ++stats.blocks;
      if (options.progress) options.progress(written.load(), total);
    }
  } catch (...) {
    failure = std::current_exception();
  }
  {
    std::lock_guard lock(mutex);
    done = true;
    if (failure || cancelled) stop = true;
  }
  cv.notify_all();
  writer.join();
  if (writer_failure) std::rethrow_exception(writer_failure);
  if (failure) std::rethrow_exception(failure);
  if (cancelled || (options.cancel && options.cancel->load()))
    throw Error(Errc::io, "", "interrupted: no output was kept");
  if (options.progress) options.progress(written.load(), total);
  stats.realizations = written.load();
  stats.write_s = write_s;
  stats.wall_s = seconds_since(t_start);
  return stats;
}

}  // namespace gustmc
