// The block scheduler: drives any EnsembleGenerator over a range of realizations in blocks, OpenMP
// across granules (16 realizations, or the generator's lane multiple), and streams each finished
// block to a BlockSink on the calling thread while the next block is generated (double buffering).
// Memory is two SoA blocks (or, when the sink does not read them, one granule buffer per thread)
// plus what the sink holds, whatever the ensemble size.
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
#include <vector>

#include "gustmc/block_sink.hpp"
#include "gustmc/component.hpp"
#include "gustmc/ensemble_buffer.hpp"
#include "gustmc/generator.hpp"

namespace gustmc {

/// Per-component running sums of the generated values (float64), for sigma-hat.
struct ComponentMoments {
  Component component;
  double sum = 0, sum_squares = 0;
  std::int64_t count = 0;
  double mean() const { return count ? sum / static_cast<double>(count) : 0.0; }
  /// Root mean square about zero: the processes are zero-mean, so this estimates sigma.
  double rms() const { return count ? std::sqrt(sum_squares / static_cast<double>(count)) : 0.0; }
};

struct EnsembleRunOptions {
  std::uint64_t seed = 1;
  std::uint64_t first_realization = 0;
  std::int64_t realizations = 1;
  std::int64_t block_realizations = 0;  ///< 0 = auto_block_realizations(...)
  int threads = 0;                      ///< 0 = OpenMP default
  /// Checked before every granule and every block written, and polled while waiting (set from a
  /// SIGINT handler): the run stops and throws.
  const std::atomic<bool>* cancel = nullptr;
  /// Called on the calling thread after each block is written and every half second while a
  /// block is generated: (realizations generated so far, total), never decreasing.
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
  double prepare_s = 0;     ///< CPU seconds of the generating threads in the GranuleConsumer
  double wait_s = 0;       ///< generating threads waiting for a free block buffer (writer behind), summed
  std::size_t buffer_bytes = 0;  ///< the two SoA blocks, or the per-thread granule buffers
  std::int64_t pieced_realizations = 0;  ///< generated in pieces of samples (GranuleConsumer::takes_pieces)
};

/// The threads a run asking for `threads` uses (0: OpenMP's default team size).
int run_threads(int threads);

/// Realizations per block: `chunk_rows` times the smallest multiple that gives each thread at
/// least two granules and the block at least ~`target_bytes` (default 32 MiB) of samples.
std::int64_t auto_block_realizations(const EnsembleGenerator& generator, std::int64_t chunk_rows,
                                     int threads, std::size_t target_bytes = std::size_t{32} << 20);

/// Runs the ensemble: generation of block b + 1 overlaps sink.write_block(b). One OpenMP team,
/// started from a thread of its own, lives for the whole run and takes the run's granules in
/// order (block b in buffer b % 2, started once block b - 2 is written; no barrier at the end of
/// a block, so a thread slowed by the writer or the kernel's own I/O work does not stall the
/// others). The thread that generated a granule also accumulates its moments, fills the
/// consumer's row_destination rows and calls its prepare_group / prepare_granule (or
/// prepare_piece) while the granule is cache-hot. The calling thread is the writer:
/// sink.write_block in order, then progress. Throws Error(Errc::io, "", "interrupted") when
/// `cancel` is set, or rethrows the sink's exception.
EnsembleRunStats run_ensemble(const EnsembleGenerator& generator, const EnsembleRunOptions& options,
                              BlockSink& sink);

}  // namespace gustmc
