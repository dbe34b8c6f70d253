// run_ensemble: one generating team takes the run's granules in order, a writer loop on the calling
// thread hands the finished blocks to the sink in order (block_scheduler.hpp).
#include "gustmc/block_scheduler.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <time.h>

#include "gustmc/error.hpp"
#include "gustmc/kernels/cpu_arch.hpp"
#include "gustmc/kernels/realization_rows.hpp"

namespace gustmc {
namespace {

/// Samples per piece of the streamed in-situ path: 16 lanes x 8192 x 4 B = 512 KiB of a
/// component, which stays in L2 while the consumer reads it.
constexpr std::int64_t kPieceSamples = 8192;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// CPU time of the calling thread [s]: what a piece of work costs whatever else shares the core.
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// The moments of realizations [r0, r1) of component c and, for those the consumer gives a
/// destination, their rows, in one pass over the data where the CPU allows it. `src` is
/// realization r0's column of a [sample][ld] array (the block itself, or the generating thread's
/// own granule buffer) and realizations [r0, r0 + readable) may be read from it.
void moments_and_rows(GranuleConsumer* consumer, const GranuleSpan& span, Component c,
                      const float* src, std::int64_t ld, std::int64_t readable, std::int64_t N,
                      double* sum1, double* sum2, bool sums_from_consumer) {
  thread_local std::vector<float> scratch;  // rows nobody wants (padding, not stored)
  const kernels::CpuArch arch = kernels::default_cpu_arch();
  const std::int64_t r0 = span.begin, r1 = span.end;
  for (std::int64_t q0 = r0; q0 < r1; q0 += 16) {
    const std::int64_t q1 = std::min(r1, q0 + 16);
    const float* x = src + (q0 - r0);
    float* dst[16];
    bool any = false;
    for (std::int64_t j = 0; j < 16; ++j) {
      dst[j] = consumer && q0 + j < q1 ? consumer->row_destination(span, q0 + j, c) : nullptr;
      any |= dst[j] != nullptr;
    }
    if (!any) {  // no rows to copy: only the sums, unless the consumer computes them anyway
      if (!sums_from_consumer)
        kernels::realization_sums(arch, x, ld, N, 0, q1 - q0, sum1 + q0, sum2 + q0);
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

/// CPU seconds of one generating thread, summed over the team at the end.
struct ThreadTimes {
  double kernel = 0, moments = 0, prepare = 0, wait = 0;
};

/// One run of run_ensemble. The run is one stream of granules (block b = granules [b G, (b + 1)
/// G)), taken in order by one team that lives for the whole run: no barrier at the end of each
/// block (a thread that finishes early starts on the next block instead of waiting for the
/// slowest granule) and no spinning between parallel regions. Block b uses buffer b % 2; a thread
/// starting a granule of block b first waits (asleep) until block b - 2 has been written. The
/// thread that finishes a block's last granule marks it complete; the writer takes complete
/// blocks in order.
class Scheduler {
 public:
  Scheduler(const EnsembleGenerator& generator, const EnsembleRunOptions& options, BlockSink& sink);
  EnsembleRunStats run();

 private:
  std::int64_t block_count(std::int64_t b) const { return b + 1 < n_blocks_ ? block_ : last_count_; }
  std::int64_t block_granules(std::int64_t b) const {
    return b + 1 < n_blocks_ ? per_block_ : n_granules_ - (n_blocks_ - 1) * per_block_;
  }
  /// A cancel request (an atomic set from a signal handler, nobody notifies) is polled while
  /// waiting; the first thread that sees it stops the others and the writer.
  bool cancel_requested();
  template <class Ready>
  void wait_until(std::unique_lock<std::mutex>& lock, Ready ready);
  void fail_writer();  // in a catch handler: the writer stops the run with its exception
  void write_blocks();
  void generate_blocks();
  /// Granule j of block b; false when the run stops.
  bool generate_granule(std::int64_t b, std::int64_t j, ThreadTimes& t);
  void generate_in_pieces(const GranuleSpan& span, std::uint64_t first_r, const BatchView<float>& sub,
                          ThreadTimes& t);
  void generate_by_groups(const GranuleSpan& span, int idx, std::uint64_t first_r,
                          const BatchView<float>& view, const BatchView<float>& sub, ThreadTimes& t);
  double* sums1(int idx, std::size_t c) { return s1_.data() + idx * per_slot_ + c * std::size_t(block_); }
  double* sums2(int idx, std::size_t c) { return s2_.data() + idx * per_slot_ + c * std::size_t(block_); }

  const EnsembleGenerator& generator_;
  const EnsembleRunOptions& options_;
  BlockSink& sink_;
  GranuleConsumer* consumer_;
  const std::chrono::steady_clock::time_point t_start_;
  std::int64_t total_, block_, g_;
  int threads_;
  EnsembleRunStats stats_;
  std::size_t C_ = 0;
  bool into_block_;
  std::vector<std::vector<Component>> groups_, all_groups_;
  std::vector<EnsembleBuffer> buffers_;          // the two block buffers
  std::vector<EnsembleBuffer> granule_buffers_;  // one per thread (granule path)
  // Per-realization sums [slot][component][realization] of the blocks in the two buffers: each
  // is summed in sample order by the thread that generated the realization, and the writer adds
  // a block's sums to the totals in realization order before writing it, blocks in order, so
  // the moments depend only on the data.
  std::size_t per_slot_;
  std::vector<char> sums_from_consumer_;
  std::vector<double> s1_, s2_;
  bool piece_capable_ = false;
  std::vector<std::vector<float>> piece_prev_;  // [thread]: each component's last sample of a piece
  std::int64_t n_blocks_, per_block_, last_count_, n_granules_;

  std::mutex mutex_;
  std::condition_variable cv_;
  std::int64_t blocks_written_ = 0;   // blocks [0, blocks_written) written (under mutex)
  std::int64_t blocks_complete_ = 0;  // complete blocks, counted in any order (under mutex)
  bool complete_[2] = {false, false};  // the block in buffer i is complete (under mutex)
  std::atomic<std::int64_t> left_[2] = {0, 0};
  std::atomic<std::int64_t> generated_{0};  // realizations of the granules done, for progress  // granules of the block in buffer i not yet done
  bool done_ = false, stop_ = false;
  std::exception_ptr writer_failure_, failure_;
  std::atomic<std::int64_t> written_{0}, next_{0}, pieced_{0};
  std::atomic<bool> failed_{false}, cancelled_{false};
  double write_s_ = 0;
};

Scheduler::Scheduler(const EnsembleGenerator& generator, const EnsembleRunOptions& options,
                     BlockSink& sink)
    : generator_(generator), options_(options), sink_(sink), consumer_(sink.granule_consumer()),
      t_start_(std::chrono::steady_clock::now()) {
  require(options.realizations >= 1, "run.realizations", static_cast<double>(options.realizations),
          "[1, inf)");
  total_ = options.realizations;
  block_ = options.block_realizations > 0 ? options.block_realizations
                                          : auto_block_realizations(generator, 1, options.threads);
  block_ = std::min(block_, total_);
  threads_ = run_threads(options.threads);
  g_ = realization_granule(generator);
  stats_.block_realizations = block_;
  for (Component c : generator.components()) stats_.moments.push_back({c});
  C_ = stats_.moments.size();

  // A sink that takes its rows through row_destination and prepare_granule and never reads the
  // block (the HDF5 file) lets each thread generate its granules into a buffer of its own,
  // [sample][g] with nothing between the rows, instead of into g-wide slices of the block's
  // [sample][ld] rows: both the kernel's stores and the moments pass's loads then stream through
  // whole pages. The blocks are then never written (their pages are never touched) and
  // write_block gets them with unspecified values.
  const SinkCapabilities caps = sink.capabilities();
  into_block_ = caps.reads_block;
  groups_ = generator.component_groups();
  all_groups_ = {generator.components()};
  buffers_.emplace_back(generator, block_);
  buffers_.emplace_back(generator, block_);
  if (!into_block_)
    for (int t = 0; t < threads_; ++t) granule_buffers_.emplace_back(generator, g_);
  stats_.buffer_bytes = into_block_ ? buffers_[0].bytes() + buffers_[1].bytes()
                                    : granule_buffers_.size() * granule_buffers_[0].bytes();
  per_slot_ = C_ * static_cast<std::size_t>(block_);
  sums_from_consumer_.resize(C_);
  bool all_sums = true;
  for (std::size_t c = 0; c < C_; ++c) {
    sums_from_consumer_[c] =
        consumer_ && caps.realization_sums[std::size_t(stats_.moments[c].component)];
    all_sums &= sums_from_consumer_[c] != 0;
  }
  s1_.resize(2 * per_slot_);
  s2_.resize(s1_.size());
  // Records of at least two pieces go in pieces where the generator and the consumer take them
  // (no rows to copy, the sums from the consumer).
  piece_capable_ = !into_block_ && all_sums && generator.generates_pieces() &&
                   generator.samples() >= 2 * kPieceSamples;
  piece_prev_.assign(piece_capable_ ? static_cast<std::size_t>(threads_) : 0,
                     std::vector<float>(static_cast<std::size_t>(6 * g_)));

  n_blocks_ = (total_ + block_ - 1) / block_;
  per_block_ = (block_ + g_ - 1) / g_;
  last_count_ = total_ - (n_blocks_ - 1) * block_;
  n_granules_ = (n_blocks_ - 1) * per_block_ + (last_count_ + g_ - 1) / g_;
  for (int i = 0; i < 2 && i < n_blocks_; ++i) left_[i] = block_granules(i);
}

bool Scheduler::cancel_requested() {
  if (options_.cancel && options_.cancel->load()) cancelled_ = true;
  return cancelled_.load();
}

template <class Ready>
void Scheduler::wait_until(std::unique_lock<std::mutex>& lock, Ready ready) {
  while (!ready() && !stop_) {
    if (cancel_requested()) {
      stop_ = true;
      cv_.notify_all();
      return;
    }
    cv_.wait_for(lock, std::chrono::milliseconds(20));
  }
}

void Scheduler::fail_writer() {
  std::lock_guard lock(mutex_);
  writer_failure_ = std::current_exception();
  stop_ = true;
  cv_.notify_all();
}

// The writer's loop, run on the calling thread (so that progress is reported there right after
// each block is written): complete blocks in order, their moments added in realization order.
void Scheduler::write_blocks() {
  for (std::int64_t b = 0; b < n_blocks_; ++b) {
    const int idx = static_cast<int>(b % 2);
    // While block b is generated, progress (realizations generated so far) every half second.
    for (bool ready = false; !ready;) {
      {
        std::unique_lock lock(mutex_);
        const auto tick = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
        wait_until(lock, [&] { return complete_[idx] || done_ || std::chrono::steady_clock::now() >= tick; });
        ready = complete_[idx];
        if (stop_ || cancel_requested() || (done_ && !complete_[idx])) {
          stop_ = true;
          cv_.notify_all();
          return;
        }
      }
      if (!ready && options_.progress) {
        try {
          options_.progress(generated_.load(), total_);
        } catch (...) {
          fail_writer();
          return;
        }
      }
    }
    const std::int64_t count = block_count(b);
    for (std::size_t c = 0; c < C_; ++c) {
      ComponentMoments& m = stats_.moments[c];
      const double* a1 = sums1(idx, c);
      const double* a2 = sums2(idx, c);
      for (std::int64_t r = 0; r < count; ++r) {
        m.sum += a1[r];
        m.sum_squares += a2[r];
      }
      m.count += count * generator_.samples();
    }
    try {
      const auto t0 = std::chrono::steady_clock::now();
      sink_.write_block(b * block_, count, buffers_[std::size_t(idx)].view());
      write_s_ += seconds_since(t0);
      written_ += count;
    } catch (...) {
      fail_writer();
      return;
    }
    {
      std::lock_guard lock(mutex_);
      complete_[idx] = false;
      // The buffer's next block (b + 2) starts with all its granules to do.
      if (b + 2 < n_blocks_) left_[idx] = block_granules(b + 2);
      blocks_written_ = b + 1;
      cv_.notify_all();
    }
    if (options_.progress && b + 1 < n_blocks_) {
      try {
        options_.progress(std::max(written_.load(), generated_.load()), total_);
      } catch (...) {
        fail_writer();
        return;
      }
    }
  }
}

// Long records the consumer only reduces: each component group in pieces of kPieceSamples
// samples, each handed over while it is in L2 (a whole 10^6-sample component of a granule is
// 64 MB).
void Scheduler::generate_in_pieces(const GranuleSpan& span, std::uint64_t first_r,
                                   const BatchView<float>& sub, ThreadTimes& t) {
  std::vector<float>& last = piece_prev_[static_cast<std::size_t>(omp_get_thread_num())];
  BatchView<float> prev = sub;
  prev.n_samples = 1;
  for (auto& p : prev.component) p = nullptr;
  double in_consumer = 0;
  const double t0 = thread_cpu_s();
  generator_.generate_pieces(
      options_.seed, first_r, g_, sub, kPieceSamples,
      [&](const std::vector<Component>& group, std::int64_t n0, std::int64_t n) {
        const double ts = thread_cpu_s();
        BatchView<float> piece = sub;
        piece.n_samples = n;
        for (auto& p : piece.component) p = nullptr;
        for (Component comp : group) piece.component[int(comp)] = sub[comp];
        consumer_->prepare_piece(span, piece, group, n0, n0 > 0 ? &prev : nullptr);
        for (Component comp : group) {  // sample n0 + n - 1 for the next piece
          float* dst = last.data() + static_cast<std::size_t>(int(comp) * g_);
          std::copy(sub[comp] + (n - 1) * sub.ld, sub[comp] + (n - 1) * sub.ld + g_, dst);
          prev.component[int(comp)] = dst;
        }
        in_consumer += thread_cpu_s() - ts;
      });
  t.kernel += thread_cpu_s() - t0 - in_consumer;
  t.prepare += in_consumer;
  pieced_ += span.count();
}

// The block path generates all components at once; the granule path one component group at a
// time, each read back (moments, rows, the consumer's prepare_group) while it is in cache: a
// granule of every component (16 x 12,500 x 6 floats, 4.8 MB) is more than L2 holds, one
// component (0.8 MB) is not.
void Scheduler::generate_by_groups(const GranuleSpan& span, int idx, std::uint64_t first_r,
                                   const BatchView<float>& view, const BatchView<float>& sub,
                                   ThreadTimes& t) {
  for (const std::vector<Component>& group : into_block_ ? all_groups_ : groups_) {
    BatchView<float> part = sub;
    if (!into_block_) {
      part.component = {};
      for (Component comp : group) part.component[int(comp)] = sub[comp];
    }
    const double t0 = thread_cpu_s();
    generator_.generate(options_.seed, first_r, g_, part);
    const double t1 = thread_cpu_s();
    for (std::size_t c = 0; c < C_; ++c) {
      const Component comp = stats_.moments[c].component;
      if (!part[comp]) continue;
      moments_and_rows(consumer_, span, comp, sub[comp], sub.ld,
                       into_block_ ? view.ld - span.begin : g_, view.n_samples, sums1(idx, c),
                       sums2(idx, c), sums_from_consumer_[c]);
    }
    const double t2 = thread_cpu_s();
    if (!into_block_ && consumer_) consumer_->prepare_group(span, sub, group);
    t.kernel += t1 - t0;
    t.moments += t2 - t1;
    t.prepare += thread_cpu_s() - t2;
  }
}

bool Scheduler::generate_granule(std::int64_t b, std::int64_t j, ThreadTimes& t) {
  const int idx = static_cast<int>(b % 2);
  {
    const auto t0 = std::chrono::steady_clock::now();
    std::unique_lock lock(mutex_);
    wait_until(lock, [&] { return blocks_written_ >= b - 1; });
    t.wait += seconds_since(t0);
    if (stop_ || cancel_requested()) {
      stop_ = true;
      cv_.notify_all();
      return false;
    }
  }
  const std::int64_t row = b * block_, count = block_count(b);
  const BatchView<float> view = buffers_[std::size_t(idx)].view();
  const std::uint64_t first = options_.first_realization + static_cast<std::uint64_t>(row);
  const GranuleSpan span{row, view.n_realizations, j * g_, std::min(count, j * g_ + g_)};
  BatchView<float> sub = view;  // lane 0 = realization row + span.begin
  if (into_block_) {
    for (auto& p : sub.component)
      if (p) p += span.begin;
    sub.n_realizations = g_;
  } else {
    sub = granule_buffers_[static_cast<std::size_t>(omp_get_thread_num())].view();
  }
  const std::uint64_t first_r = first + static_cast<std::uint64_t>(span.begin);
  const bool in_pieces = piece_capable_ && consumer_->takes_pieces(span, view.n_samples);
  if (in_pieces)
    generate_in_pieces(span, first_r, sub, t);
  else
    generate_by_groups(span, idx, first_r, view, sub, t);
  const double t2 = thread_cpu_s();
  if (consumer_) {
    consumer_->prepare_granule(span, sub);
    for (std::size_t c = 0; c < C_; ++c)
      if (sums_from_consumer_[c])
        consumer_->realization_sums(span, stats_.moments[c].component, sums1(idx, c) + span.begin,
                                    sums2(idx, c) + span.begin);
  }
  t.prepare += thread_cpu_s() - t2;
  generated_ += span.count();
  if (--left_[idx] == 0) {
    std::lock_guard lock(mutex_);
    complete_[idx] = true;
    ++blocks_complete_;
    cv_.notify_all();
  }
  return true;
}

// The generating team, started from a thread of its own (its first thread is that thread).
void Scheduler::generate_blocks() {
  const auto t_generate = std::chrono::steady_clock::now();
  const int team = static_cast<int>(std::min<std::int64_t>(threads_, n_granules_));
  double kernel_s = 0, moments_s = 0, prepare_s = 0, wait_s = 0;
  // Nested parallel regions inside generate() run serially.
#pragma omp parallel num_threads(team) reduction(+ : kernel_s, moments_s, prepare_s, wait_s)
  {
    ThreadTimes t;
    for (std::int64_t k; !failed_.load() && (k = next_++) < n_granules_;) {
      try {
        if (!generate_granule(k / per_block_, k % per_block_, t)) break;
      } catch (...) {
        std::lock_guard lock(mutex_);
        if (!failure_) failure_ = std::current_exception();
        failed_ = true;
        stop_ = true;
        cv_.notify_all();
      }
    }
    kernel_s += t.kernel;
    moments_s += t.moments;
    prepare_s += t.prepare;
    wait_s += t.wait;
  }
  std::lock_guard lock(mutex_);
  stats_.kernel_cpu_s = kernel_s;
  stats_.moments_s = moments_s;
  stats_.prepare_s = prepare_s;
  stats_.wait_s = wait_s;
  stats_.generate_s = seconds_since(t_generate);
  done_ = true;
  if (failure_ || cancelled_) stop_ = true;
  cv_.notify_all();
}

EnsembleRunStats Scheduler::run() {
  std::thread generating;
  try {
    generating = std::thread([this] { generate_blocks(); });
  } catch (...) {
    failure_ = std::current_exception();
  }
  if (generating.joinable()) {
    write_blocks();
    generating.join();
  }
  stats_.pieced_realizations = pieced_.load();
  stats_.blocks = blocks_complete_;
  if (writer_failure_) std::rethrow_exception(writer_failure_);
  if (failure_) std::rethrow_exception(failure_);
  if (cancelled_ || (options_.cancel && options_.cancel->load()))
    throw Error(Errc::io, "", "interrupted: no output was kept");
  if (options_.progress) options_.progress(written_.load(), total_);
  stats_.realizations = written_.load();
  stats_.write_s = write_s_;
  stats_.wall_s = seconds_since(t_start_);
  return stats_;
}

}  // namespace

int run_threads(int threads) { return threads > 0 ? threads : omp_get_max_threads(); }

std::int64_t auto_block_realizations(const EnsembleGenerator& generator, std::int64_t chunk_rows,
                                     int threads, std::size_t target_bytes) {
  const std::int64_t g = realization_granule(generator);
  const std::int64_t row_bytes = generator.samples() *
                                 static_cast<std::int64_t>(generator.components().size() * sizeof(float));
  const std::int64_t min_rows = std::max<std::int64_t>(
      2 * run_threads(threads) * g,
      static_cast<std::int64_t>(target_bytes) / std::max<std::int64_t>(row_bytes, 1));
  chunk_rows = std::max<std::int64_t>(chunk_rows, 1);
  return std::max<std::int64_t>(1, (min_rows + chunk_rows - 1) / chunk_rows) * chunk_rows;
}

EnsembleRunStats run_ensemble(const EnsembleGenerator& generator, const EnsembleRunOptions& options,
                              BlockSink& sink) {
  Scheduler scheduler(generator, options, sink);
  return scheduler.run();
}

}  // namespace gustmc
