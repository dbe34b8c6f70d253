// Realizations generated straight into caller-owned rows: component c of realization i as one
// contiguous run of samples (the [realization][sample] layout of the gustmc-ensemble file), through
// the block scheduler, so that the rows hold the same bits as the file `gustmc run` writes.
#pragma once
#include <atomic>
#include <cstdint>
#include <vector>

#include "gustmc/block_scheduler.hpp"
#include "gustmc/component.hpp"
#include "gustmc/generator.hpp"

namespace gustmc {

/// Where the rows go: for each component of the generator (in components() order) a base pointer
/// (nullptr: that component's rows are not kept) and the distance between realizations' rows
/// [floats], at least generator.samples(). Realization first + i of component k starts at
/// rows[k] + i * row_stride[k].
struct RowDestinations {
  std::vector<float*> rows;
  std::vector<std::int64_t> row_stride;
};

/// Realizations [first, first + count) of `generator` into `out`, one OpenMP team over granules
/// (run_ensemble with `threads`, 0 = OpenMP default); the engine copies each granule's rows while
/// it accumulates the moments, so no value is read twice. `cancel` as in EnsembleRunOptions.
/// Throws Error(invalid_input, "out", ...) for destinations that do not match the generator and
/// Error(io, "", "interrupted") when cancelled (the rows are then partly written).
EnsembleRunStats generate_rows(const EnsembleGenerator& generator, std::uint64_t seed,
                               std::uint64_t first, std::int64_t count, const RowDestinations& out,
                               int threads = 0, const std::atomic<bool>* cancel = nullptr);

}  // namespace gustmc
