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
#include <sys/mman.h>
#include <time.h>

#include "gustmc/error.hpp"
#include "gustmc/kernels/cpu_arch.hpp"
#include "gustmc/kernels/realization_rows.hpp"

namespace gustmc {
namespace {

constexpr std::int64_t kAlignFloats = 16;  // 64 bytes: a zmm register, a cache line
/// Samples per piece of the streamed in-situ path: 16 lanes x 8192 x 4 B = 512 KiB of a
/// component, in L2 (2 MiB per core here) while the sink reads it.
constexpr std::int64_t kPieceSamples = 8192;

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

/// The moments of realizations [r0, r1) of component c of the block and, for those the sink
/// gives a destination, their rows, in one pass over the data where the CPU allows it. `src` is
/// realization r0's column of a [sample][ld] array (the block itself, or the generating thread's
/// own granule buffer) and realizations [r0, r0 + readable) may be read from it.
void moments_and_rows(BlockSink& sink, std::int64_t row, std::int64_t block_rows, Component c,
                      const float* src, std::int64_t ld, std::int64_t readable, std::int64_t N,
                      std::int64_t r0, std::int64_t r1, double* sum1, double* sum2,
                      bool sums_from_sink) {
  thread_local std::vector<float> scratch;  // rows nobody wants (padding, not stored)
  const kernels::CpuArch arch = kernels::default_cpu_arch();
  for (std::int64_t q0 = r0; q0 < r1; q0 += 16) {
    const std::int64_t q1 = std::min(r1, q0 + 16);
    const float* x = src + (q0 - r0);
    float* dst[16];
    bool any = false;
    for (std::int64_t j = 0; j < 16; ++j) {
      dst[j] = q0 + j < q1 ? sink.row_destination(row, block_rows, q0 + j, c) : nullptr;
      any |= dst[j] != nullptr;
    }
    if (!any) {  // no rows to copy: only the sums, unless the sink computes them anyway
      if (!sums_from_sink) kernels::realization_sums(arch, x, ld, N, 0, q1 - q0, sum1 + q0, sum2 + q0);
      continue;
    }
    if (q0 - r0 + 16 <= readable) {  // the whole group is readable: one fused pass
      if (scratch.size() < static_cast<std::size_t>(N)) scratch.resize(static_cast<std::size_t>(N));
      for (float*& d : dst)
        if (!d) d = scratch.data();
      double m1[16], m2[16];
      kernels::realization_sums_rows16(arch, x, ld, N, dst, m1, m2);
      std::copy(m1, m1 + (q1 - q0), sum1 + q0);
      std::copy(m2, m2 + (q1 - q0), sum2 + q0);
      continue;
    }
    kernels::realization_sums(arch, x, ld, N, 0, q1 - q0, sum1 + q0, sum2 + q0);
    for (std::int64_t j = 0; j < q1 - q0; ++j)
      if (dst[j]) kernels::realization_rows(arch, x, ld, N, j, 1, &dst[j]);
  }
}

}  // namespace

void EnsembleGenerator::generate_pieces(std::uint64_t, std::uint64_t, std::int64_t,
                                        const BatchView<float>&, std::int64_t, const PieceDone&) const {
  throw Error(Errc::invalid_input, "generator.method",
              method() + " does not generate records in pieces (generates_pieces() is false)");
}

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
  // Large buffers in transparent huge pages where the kernel offers them (madvise mode): a
  // fresh 600 MB run otherwise takes ~25,000 page faults on its buffers, each a VM exit here.
  constexpr std::size_t kHugePage = std::size_t{2} << 20;
  void* p = nullptr;
  if (bytes_ >= kHugePage) {
    const std::size_t size = (bytes_ + kHugePage - 1) / kHugePage * kHugePage;
    p = std::aligned_alloc(kHugePage, size);
    if (p) ::madvise(p, size, MADV_HUGEPAGE);
  } else {
    p = std::aligned_alloc(64, std::max<std::size_t>((bytes_ + 63) / 64 * 64, 64));
  }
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

  // Sinks that take their rows through row_destination and prepare_granule and never read the
  // block (the HDF5 file) let each thread generate its granules into a buffer of its own,
  // [sample][g] with nothing between the rows, instead of into g-wide slices of the block's
  // [sample][ld] rows: there both the kernel's stores and the moments pass's loads stream
  // through whole pages (measured on one core here, sos-reinsch: 818 instead of 1150 us per
  // realization for the kernel, and a 2.5-2.8x cheaper moments + rows pass). The blocks are then
  // never written (their pages are never touched) and write_block gets them with unspecified
  // values.
  const bool into_block = sink.reads_block();
  const std::vector<std::vector<Component>> groups = generator.component_groups(),
                                            all_groups = {generator.components()};
  EnsembleBuffer buffers[2] = {EnsembleBuffer(generator, block), EnsembleBuffer(generator, block)};
  std::vector<EnsembleBuffer> granule_buffers;
  if (!into_block)
    for (int t = 0; t < threads; ++t) granule_buffers.emplace_back(generator, g);
  stats.buffer_bytes = into_block ? buffers[0].bytes() + buffers[1].bytes()
                                  : granule_buffers.size() * granule_buffers[0].bytes();
  // Per-realization sums [slot][component][realization] of the blocks in the two buffers: each
  // is summed in sample order by the thread that generated the realization, and the writer adds
  // a block's sums to the totals in realization order before writing it, blocks in order, so
  // the moments depend only on the data.
  const std::size_t per_slot = C * static_cast<std::size_t>(block);
  std::vector<char> sums_from_sink(C);
  for (std::size_t c = 0; c < C; ++c)
    sums_from_sink[c] = sink.provides_realization_sums(stats.moments[c].component);
  std::vector<double> s1(2 * per_slot), s2(s1.size());
  // Records of at least two pieces go in pieces where the generator and the sink take them (no
  // rows to copy, the sums from the sink); piece_prev[thread] holds each component's last sample
  // of the piece before.
  bool all_sums = true;
  for (char f : sums_from_sink) all_sums &= f != 0;
  const bool piece_capable = !into_block && all_sums && generator.generates_pieces() &&
                             generator.samples() >= 2 * kPieceSamples;
  std::vector<std::vector<float>> piece_prev(
      piece_capable ? static_cast<std::size_t>(threads) : 0,
      std::vector<float>(static_cast<std::size_t>(6 * g)));

  // The run as one stream of granules (block b = granules [b G, (b + 1) G)), taken in order by
  // one team that lives for the whole run: no barrier at the end of each block (a thread that
  // finishes early starts on the next block instead of waiting for the slowest granule) and no
  // spinning between parallel regions. Block b uses buffer b % 2; a thread starting a granule of
  // block b first waits (asleep) until block b - 2 has been written. The thread that finishes a
  // block's last granule marks it complete; the writer takes complete blocks in order.
  const std::int64_t n_blocks = (total + block - 1) / block;
  const std::int64_t per_block = (block + g - 1) / g;
  const std::int64_t last_count = total - (n_blocks - 1) * block;
  const std::int64_t n_granules = (n_blocks - 1) * per_block + (last_count + g - 1) / g;
  auto block_count = [&](std::int64_t b) { return b + 1 < n_blocks ? block : last_count; };
  auto block_granules = [&](std::int64_t b) {
    return b + 1 < n_blocks ? per_block : n_granules - (n_blocks - 1) * per_block;
  };

  std::mutex mutex;
  std::condition_variable cv;
  std::int64_t blocks_written = 0;   // blocks [0, blocks_written) written (under mutex)
  std::int64_t blocks_complete = 0;  // complete blocks, counted in any order (under mutex)
  bool complete[2] = {false, false};  // the block in buffer i is complete (under mutex)
  std::atomic<std::int64_t> left[2] = {0, 0};  // granules of the block in buffer i not yet done
  bool done = false, stop = false;
  std::exception_ptr writer_failure, failure;
  std::atomic<std::int64_t> written{0}, next{0}, pieced{0};
  std::atomic<bool> failed{false}, cancelled{false};
  double write_s = 0;
  for (int i = 0; i < 2 && i < n_blocks; ++i) left[i] = block_granules(i);
  // A cancel request (an atomic set from a signal handler, nobody notifies) is polled while
  // waiting; the first thread that sees it stops the others and the writer.
  auto cancel_requested = [&] {
    if (options.cancel && options.cancel->load()) cancelled = true;
    return cancelled.load();
  };
  auto wait_until = [&](std::unique_lock<std::mutex>& lock, auto ready) {
    while (!ready() && !stop) {
      if (cancel_requested()) {
        stop = true;
        cv.notify_all();
        return;
      }
      cv.wait_for(lock, std::chrono::milliseconds(20));
    }
  };

  // The writer's loop, run on the calling thread (so that progress is reported there right after
  // each block is written): complete blocks in order, their moments added in realization order.
  auto fail_writer = [&] {  // in a catch handler: the writer stops the run with its exception
    std::lock_guard lock(mutex);
    writer_failure = std::current_exception();
    stop = true;
    cv.notify_all();
  };
  auto write_blocks = [&] {
    for (std::int64_t b = 0; b < n_blocks; ++b) {
      const int idx = static_cast<int>(b % 2);
      {
        std::unique_lock lock(mutex);
        wait_until(lock, [&] { return complete[idx] || done; });
        if (stop || !complete[idx] || cancel_requested()) {
          stop = true;
          cv.notify_all();
          return;
        }
      }
      const std::int64_t count = block_count(b);
      for (std::size_t c = 0; c < C; ++c) {
        ComponentMoments& m = stats.moments[c];
        const double* a1 = s1.data() + idx * per_slot + c * static_cast<std::size_t>(block);
        const double* a2 = s2.data() + idx * per_slot + c * static_cast<std::size_t>(block);
        for (std::int64_t r = 0; r < count; ++r) {
          m.sum += a1[r];
          m.sum_squares += a2[r];
        }
        m.count += count * generator.samples();
      }
      try {
        const auto t0 = std::chrono::steady_clock::now();
        sink.write_block(b * block, count, buffers[idx].view());
        write_s += seconds_since(t0);
        written += count;
      } catch (...) {
        fail_writer();
        return;
      }
      {
        std::lock_guard lock(mutex);
        complete[idx] = false;
        // The buffer's next block (b + 2) starts with all its granules to do.
        if (b + 2 < n_blocks) left[idx] = block_granules(b + 2);
        blocks_written = b + 1;
        cv.notify_all();
      }
      if (options.progress && b + 1 < n_blocks) {
        try {
          options.progress(written.load(), total);
        } catch (...) {
          fail_writer();
          return;
        }
      }
    }
  };

  double kernel_s = 0, moments_s = 0, prepare_s = 0, wait_s = 0;
  // The generating team, started from a thread of its own (its first thread is that thread).
  auto generate_blocks = [&] {
    const auto t_generate = std::chrono::steady_clock::now();
    const int team = static_cast<int>(std::min<std::int64_t>(threads, n_granules));
    // Nested parallel regions inside generate() run serially.
#pragma omp parallel num_threads(team) reduction(+ : kernel_s, moments_s, prepare_s, wait_s)
    {
      for (std::int64_t k; !failed.load() && (k = next++) < n_granules;) {
        const std::int64_t b = k / per_block, j = k % per_block;
        const int idx = static_cast<int>(b % 2);
        try {
          {
            const auto t0 = std::chrono::steady_clock::now();
            std::unique_lock lock(mutex);
            wait_until(lock, [&] { return blocks_written >= b - 1; });
            wait_s += seconds_since(t0);
            if (stop || cancel_requested()) {
              stop = true;
              cv.notify_all();
              break;
            }
          }
          const std::int64_t row = b * block, count = block_count(b);
          const BatchView<float> view = buffers[idx].view();
          const std::uint64_t first = options.first_realization + static_cast<std::uint64_t>(row);
          const std::int64_t r0 = j * g, r1 = std::min(count, r0 + g);
          BatchView<float> sub = view;
          if (into_block) {
            for (auto& p : sub.component)
              if (p) p += r0;
            sub.n_realizations = g;
          } else {
            sub = granule_buffers[static_cast<std::size_t>(omp_get_thread_num())].view();
          }
          // The block path generates all components at once; the granule path one component
          // group at a time, each read back (moments, rows, the sink's prepare_components) while
          // it is in cache: a granule of every component (16 x 12,500 x 6 floats, 4.8 MB) is
          // more than L2 holds, one component (0.8 MB) is not.
          const std::uint64_t first_r = first + static_cast<std::uint64_t>(r0);
          const bool in_pieces = !into_block && piece_capable &&
                                 sink.takes_pieces(row, r0, r1, view.n_samples);
          if (in_pieces) {
            // Long records the sink only reduces: each component group in pieces of
            // kPieceSamples samples, each handed over while it is in L2 (a whole 10^6-sample
            // component of a granule is 64 MB).
            std::vector<float>& last = piece_prev[static_cast<std::size_t>(omp_get_thread_num())];
            BatchView<float> prev = sub;
            prev.n_samples = 1;
            for (auto& p : prev.component) p = nullptr;
            double in_sink = 0;
            const double t0 = thread_cpu_s();
            generator.generate_pieces(
                options.seed, first_r, g, sub, kPieceSamples,
                [&](const std::vector<Component>& group, std::int64_t n0, std::int64_t n) {
                  const double ts = thread_cpu_s();
                  BatchView<float> piece = sub;
                  piece.n_samples = n;
                  for (auto& p : piece.component) p = nullptr;
                  for (Component comp : group) piece.component[int(comp)] = sub[comp];
                  sink.prepare_piece(row, view.n_realizations, r0, r1, piece, group, n0,
                                     n0 > 0 ? &prev : nullptr);
                  for (Component comp : group) {  // sample n0 + n - 1 for the next piece
                    float* dst = last.data() + static_cast<std::size_t>(int(comp) * g);
                    std::copy(sub[comp] + (n - 1) * sub.ld, sub[comp] + (n - 1) * sub.ld + g, dst);
                    prev.component[int(comp)] = dst;
                  }
                  in_sink += thread_cpu_s() - ts;
                });
            kernel_s += thread_cpu_s() - t0 - in_sink;
            prepare_s += in_sink;
            pieced += r1 - r0;
          }
          for (const std::vector<Component>& group :
               in_pieces ? std::vector<std::vector<Component>>{} : into_block ? all_groups : groups) {
            BatchView<float> part = sub;
            if (!into_block) {
              part.component = {};
              for (Component comp : group) part.component[int(comp)] = sub[comp];
            }
            const double t0 = thread_cpu_s();
            generator.generate(options.seed, first_r, g, part);
            const double t1 = thread_cpu_s();
            for (std::size_t c = 0; c < C; ++c) {
              const Component comp = stats.moments[c].component;
              if (!part[comp]) continue;
              const std::size_t at = idx * per_slot + c * static_cast<std::size_t>(block);
              moments_and_rows(sink, row, view.n_realizations, comp, sub[comp], sub.ld,
                               into_block ? view.ld - r0 : g, view.n_samples, r0, r1,
                               s1.data() + at, s2.data() + at, sums_from_sink[c]);
            }
            const double t2 = thread_cpu_s();
            if (!into_block) sink.prepare_components(row, view.n_realizations, r0, r1, sub, group);
            kernel_s += t1 - t0;
            moments_s += t2 - t1;
            prepare_s += thread_cpu_s() - t2;
          }
          const double t2 = thread_cpu_s();
          if (into_block)
            sink.prepare_rows(row, r0, r1, view);
          else
            sink.prepare_granule(row, view.n_realizations, r0, r1, sub);
          for (std::size_t c = 0; c < C; ++c)
            if (sums_from_sink[c]) {
              const std::size_t at = idx * per_slot + c * static_cast<std::size_t>(block);
              sink.realization_sums(row, r0, r1, stats.moments[c].component, s1.data() + at + r0,
                                    s2.data() + at + r0);
            }
          prepare_s += thread_cpu_s() - t2;
          if (--left[idx] == 0) {
            std::lock_guard lock(mutex);
            complete[idx] = true;
            ++blocks_complete;
            cv.notify_all();
          }
        } catch (...) {
          std::lock_guard lock(mutex);
          if (!failure) failure = std::current_exception();
          failed = true;
          stop = true;
          cv.notify_all();
        }
      }
    }
    std::lock_guard lock(mutex);
    stats.generate_s = seconds_since(t_generate);
    done = true;
    if (failure || cancelled) stop = true;
    cv.notify_all();
  };

  std::thread generating;
  try {
    generating = std::thread(generate_blocks);
  } catch (...) {
    failure = std::current_exception();
  }
  if (generating.joinable()) {
    write_blocks();
    generating.join();
  }
  stats.kernel_cpu_s = kernel_s;
  stats.moments_s = moments_s;
  stats.prepare_s = prepare_s;
  stats.wait_s = wait_s;
  stats.pieced_realizations = pieced.load();
  stats.blocks = blocks_complete;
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
