// The ensemble engine: drives any EnsembleGenerator over a range of realizations in blocks,
// OpenMP across granules (16 realizations), and streams each finished block to a BlockSink on the
// calling thread while the next block is generated (double buffering). Memory is two SoA blocks
// (or, when no sink reads them, one granule buffer per thread) plus what the sink holds, whatever
// the ensemble size.
//
// Reproducibility: realization r is computed by generator.generate(seed, first, count, ...) for
// some sub-range containing r, and the generator contract makes its bits independent of that
// sub-range, so the output does not depend on threads, block size or --realizations A:B.
#pragma once
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "gustmc/component.hpp"
#include "gustmc/generator.hpp"

namespace gustmc {

/// A caller-owned SoA buffer for `realizations` realizations of `generator` (64-byte aligned,
/// ld padded to the generator's lane multiple and to 16 floats so sub-blocks stay aligned).
class EnsembleBuffer {
 public:
  EnsembleBuffer(const EnsembleGenerator& generator, std::int64_t realizations);
  EnsembleBuffer(std::vector<Component> components, std::int64_t samples, std::int64_t realizations,
                 int lane_multiple);
  const BatchView<float>& view() const noexcept { return view_; }
  /// Element (sample n, realization r) of component c.
  float at(Component c, std::int64_t n, std::int64_t r) const { return view_[c][n * view_.ld + r]; }
  std::int64_t capacity() const noexcept { return capacity_; }  ///< padded realization count
  std::size_t bytes() const noexcept { return bytes_; }

 private:
  struct Free {
    void operator()(float* p) const noexcept;
  };
  std::unique_ptr<float, Free> storage_;
  BatchView<float> view_;
  std::int64_t capacity_ = 0;
  std::size_t bytes_ = 0;
};

/// Granularity of the sub-blocks handed to one thread: the lane multiple, rounded up so that a
/// sub-block starts on a 64-byte boundary (16 floats).
std::int64_t realization_granule(const EnsembleGenerator& generator);

/// Library entry point (a): realizations [first, first + count) into `out` (out.ld >= count
/// rounded up to realization_granule, 64-byte aligned), split over `threads` OpenMP threads
/// (0 = default). Realizations past `count` in the padding are generated too and are valid.
void generate_parallel(const EnsembleGenerator& generator, std::uint64_t seed,
                       std::uint64_t first_realization, std::int64_t count,
                       const BatchView<float>& out, int threads = 0);

/// Per-component running sums of the generated values (float64), for sigma-hat.
struct ComponentMoments {
  Component component;
  double sum = 0, sum_squares = 0;
  std::int64_t count = 0;
  double mean() const { return count ? sum / static_cast<double>(count) : 0.0; }
  /// Root mean square about zero: the processes are zero-mean, so this estimates sigma.
  double rms() const { return count ? std::sqrt(sum_squares / static_cast<double>(count)) : 0.0; }
};

/// Receives finished blocks in order, on the writer thread (run_ensemble's calling thread, which
/// generates nothing itself). `row` counts realizations from the
/// start of the run (0 = first_realization); only the first `count` realizations of `block` are
/// meaningful.
class BlockSink {
 public:
  virtual ~BlockSink() = default;
  virtual void write_block(std::int64_t row, std::int64_t count, const BatchView<float>& block) = 0;
  /// Optional early look at a block while its values are still in cache, for sinks that
  /// reorganize the data (the HDF5 writer transposes it into its chunk buffers here, so that its
  /// write_block only issues the writes). Called by run_ensemble on the generating (OpenMP)
  /// threads, concurrently for disjoint ranges, as soon as realizations [begin, end) (relative to
  /// `row`) of the block that write_block(row, count, block) will later receive are final; `block`
  /// is that same view. Each realization of a block is prepared exactly once, before the block's
  /// write_block; preparation of the next block may run while write_block runs (two block buffers
  /// are in flight). Other drivers may never call it: write_block must not depend on it.
  virtual void prepare_rows(std::int64_t row, std::int64_t begin, std::int64_t end,
                            const BatchView<float>& block) {
    (void)row, (void)begin, (void)end, (void)block;
  }
  /// Optional, for sinks that store each realization as a contiguous row of samples (the HDF5
  /// writer's chunks): where run_ensemble should copy the n_samples values of realization
  /// `row + r` of component `c`, or nullptr. `rows` is the block buffer's realization count (an
  /// upper bound of the block's count). Called on the generating threads, concurrently, before
  /// prepare_rows of the same realizations; the engine then fills the row in the pass that
  /// accumulates the moments, so each value is read from memory once.
  virtual float* row_destination(std::int64_t row, std::int64_t rows, std::int64_t r, Component c) {
    (void)row, (void)rows, (void)r, (void)c;
    return nullptr;
  }
  /// Whether write_block reads the values of `block` after every realization of it went
  /// through row_destination and prepare_granule. When no sink does (false), run_ensemble
  /// generates each granule into the generating thread's own contiguous buffer instead of into
  /// the block ([sample][16] rows with nothing between them instead of a 64-byte slice of every
  /// [sample][ld] row of the block: faster kernels and a cheaper moments and rows pass), calls
  /// prepare_granule instead of prepare_rows, never writes the block, and hands write_block a
  /// block whose values are unspecified (only its shape, n_samples and ld are meaningful).
  virtual bool reads_block() const { return true; }
  /// prepare_rows from a granule buffer: realizations [begin, end) (relative to `row`) of the
  /// block of at most `rows` realizations that write_block(row, ...) will receive, lane i of
  /// `granule` being realization row + begin + i (any ld; lanes readable up to end - begin
  /// rounded up to 16). Called on the generating threads, concurrently, when reads_block() is
  /// false, once per realization and before the block's write_block.
  virtual void prepare_granule(std::int64_t row, std::int64_t rows, std::int64_t begin,
                               std::int64_t end, const BatchView<float>& granule) {
    (void)row, (void)rows, (void)begin, (void)end, (void)granule;
  }
  /// In the granule path run_ensemble generates a granule one component group at a time
  /// (EnsembleGenerator::component_groups) and calls this after each group with its components,
  /// which are then final in `granule` (the others may not be yet) and still in cache; then
  /// prepare_granule once, with every component final. A sink that does a component's work here
  /// does not do it again in prepare_granule of the same realizations. Same threads and
  /// concurrency as prepare_granule.
  virtual void prepare_components(std::int64_t row, std::int64_t rows, std::int64_t begin,
                                  std::int64_t end, const BatchView<float>& granule,
                                  const std::vector<Component>& group) {
    (void)row, (void)rows, (void)begin, (void)end, (void)granule, (void)group;
  }
  /// Whether realizations [begin, end) of the block at `row` (records of n_samples samples) may be
  /// generated in pieces of samples (EnsembleGenerator::generate_pieces, for records longer than
  /// a few pieces) and handed over by prepare_piece alone: the sink needs nothing of them but what
  /// it computes piece by piece, no rows (row_destination is nullptr for them) and provides the
  /// realization sums of every component. prepare_granule still follows, with the granule's
  /// values unspecified.
  virtual bool takes_pieces(std::int64_t row, std::int64_t begin, std::int64_t end,
                            std::int64_t n_samples) const {
    (void)row, (void)begin, (void)end, (void)n_samples;
    return false;
  }
  /// Samples [n0, n0 + piece.n_samples) of the group's components of realizations [begin, end) in
  /// rows [0, piece.n_samples) of `piece` (lanes as in prepare_granule), in sample order per
  /// group; `prev` (n0 > 0) holds each component's sample n0 - 1 in its row 0 (same lanes), else
  /// nullptr. Same threads and concurrency as prepare_granule.
  virtual void prepare_piece(std::int64_t row, std::int64_t rows, std::int64_t begin,
                             std::int64_t end, const BatchView<float>& piece,
                             const std::vector<Component>& group, std::int64_t n0,
                             const BatchView<float>* prev) {
    (void)row, (void)rows, (void)begin, (void)end, (void)piece, (void)group, (void)n0, (void)prev;
  }
  /// Whether the sink computes, in prepare_rows / prepare_granule, each realization's sums of x
  /// and x^2 of component c over all its samples (double, in sample order: the bits of
  /// run_ensemble's own moments pass), so that run_ensemble can take them from realization_sums
  /// instead of reading the data once more (the in-situ analysis: 0.3 ns per sample and core).
  virtual bool provides_realization_sums(Component c) const {
    (void)c;
    return false;
  }
  /// Those sums of realizations [begin, end) of the block at `row`, into sum1 / sum2[r - begin];
  /// called by the thread that prepared them, right after, for each c provided.
  virtual void realization_sums(std::int64_t row, std::int64_t begin, std::int64_t end, Component c,
                                double* sum1, double* sum2) {
    (void)row, (void)begin, (void)end, (void)c, (void)sum1, (void)sum2;
  }
};

/// Copies realizations [r0, r0 + rows) (rows <= 16) of one component of an SoA block
/// ([sample][ld]) to dst[i][0 .. n_samples): 16 x 16 register transposes (AVX-512 where the CPU
/// has it, else 4 x 4 SSE2), each source cache line read once.
void copy_realizations_to_rows(const float* src, std::int64_t ld, std::int64_t n_samples,
                               std::int64_t r0, std::int64_t rows, float* const* dst);

struct EnsembleRunOptions {
  std::uint64_t seed = 1;
  std::uint64_t first_realization = 0;
  std::int64_t realizations = 1;
  std::int64_t block_realizations = 0;  ///< 0 = auto_block_realizations(...)
  int threads = 0;                      ///< 0 = OpenMP default
  /// Checked before every granule and every block written, and polled while waiting (set from a
  /// SIGINT handler): the run stops and throws.
  const std::atomic<bool>* cancel = nullptr;
  /// Called on the calling thread after each block is written: (realizations done, total).
  std::function<void(std::int64_t, std::int64_t)> progress;
};

struct EnsembleRunStats {
  std::vector<ComponentMoments> moments;
  std::int64_t realizations = 0;
  std::int64_t blocks = 0;
  std::int64_t block_realizations = 0;
  double wall_s = 0;       ///< whole run
  double generate_s = 0;   ///< wall time of the generating team
  double write_s = 0;      ///< writer thread inside the sink
  double kernel_cpu_s = 0;  ///< CPU seconds of the generating threads in generator.generate
  double moments_s = 0;     ///< CPU seconds of the generating threads in the moments
  double prepare_s = 0;     ///< CPU seconds of the generating threads in BlockSink::prepare_rows
  double wait_s = 0;       ///< generating threads waiting for a free block buffer (writer behind), summed
  std::size_t buffer_bytes = 0;  ///< the two SoA blocks, or the per-thread granule buffers
  std::int64_t pieced_realizations = 0;  ///< generated in pieces of samples (BlockSink::takes_pieces)
};

/// Realizations per block: `chunk_rows` times the smallest multiple that gives each thread at
/// least two granules and the block at least ~`target_bytes` (default 32 MiB) of samples.
std::int64_t auto_block_realizations(const EnsembleGenerator& generator, std::int64_t chunk_rows,
                                     int threads, std::size_t target_bytes = std::size_t{32} << 20);

/// Runs the ensemble: generation of block b + 1 overlaps sink->write_block(b). One OpenMP team,
/// started from a thread of its own, lives for the whole run and takes the run's granules in
/// order (block b in buffer b % 2, started once block b - 2 is written; no barrier at the end of
/// a block, so a thread slowed by the writer or the kernel's own I/O work does not stall the
/// others). The thread that generated a granule also accumulates its moments, fills the sink's
/// row_destination rows and calls sink.prepare_rows (or prepare_granule, when the sink does not
/// read the block and the granule was generated into the thread's own buffer) while it is
/// cache-hot. The calling thread is the writer: sink.write_block in order, then progress. Throws
/// Error(Errc::io, "", "interrupted") when `cancel` is set, or rethrows the sink's exception.
EnsembleRunStats run_ensemble(const EnsembleGenerator& generator, const EnsembleRunOptions& options,
                              BlockSink& sink);

}  // namespace gustmc
