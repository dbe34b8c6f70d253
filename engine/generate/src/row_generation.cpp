// generate_rows: run_ensemble with a sink whose granule consumer hands out the caller's rows
// (row_generation.hpp).
#include "gustmc/row_generation.hpp"

#include <array>
#include <string>

#include "gustmc/block_sink.hpp"
#include "gustmc/error.hpp"

namespace gustmc {
namespace {

/// Gives the scheduler the caller's rows and never reads a block.
class RowSink final : public BlockSink, private GranuleConsumer {
 public:
  RowSink(const EnsembleGenerator& generator, const RowDestinations& out, std::int64_t count)
      : out_(out), count_(count) {
    index_.fill(-1);
    const std::vector<Component> comps = generator.components();
    for (std::size_t k = 0; k < comps.size(); ++k) index_[static_cast<int>(comps[k])] = static_cast<int>(k);
  }
  void write_block(std::int64_t, std::int64_t, const BatchView<float>&) override {}
  SinkCapabilities capabilities() const override {
    SinkCapabilities caps;
    caps.reads_block = false;
    return caps;
  }
  GranuleConsumer* granule_consumer() override { return this; }

 private:
  float* row_destination(const GranuleSpan& span, std::int64_t r, Component c) override {
    const int k = index_[static_cast<int>(c)];
    const std::int64_t i = span.row + r;
    if (k < 0 || i < 0 || i >= count_ || !out_.rows[static_cast<std::size_t>(k)]) return nullptr;
    return out_.rows[static_cast<std::size_t>(k)] + i * out_.row_stride[static_cast<std::size_t>(k)];
  }
  void prepare_granule(const GranuleSpan&, const BatchView<float>&) override {}

  const RowDestinations& out_;
  std::int64_t count_;
  std::array<int, 6> index_{};
};

}  // namespace

EnsembleRunStats generate_rows(const EnsembleGenerator& generator, std::uint64_t seed,
                               std::uint64_t first, std::int64_t count, const RowDestinations& out,
                               int threads, const std::atomic<bool>* cancel) {
  const std::size_t n = generator.components().size();
  if (out.rows.size() != n || out.row_stride.size() != n)
    throw Error(Errc::invalid_input, "out",
                "expected " + std::to_string(n) + " components, got " + std::to_string(out.rows.size()));
  for (std::size_t k = 0; k < n; ++k)
    if (out.rows[k] && out.row_stride[k] < generator.samples())
      throw Error(Errc::invalid_input, "out",
                  "row stride " + std::to_string(out.row_stride[k]) + " is below the " +
                      std::to_string(generator.samples()) + " samples of a realization");
  if (count < 1) throw Error(Errc::invalid_input, "realizations", "count must be >= 1");
  EnsembleRunOptions options;
  options.seed = seed;
  options.first_realization = first;
  options.realizations = count;
  options.threads = threads;
  options.cancel = cancel;
  RowSink sink(generator, out, count);
  return run_ensemble(generator, options, sink);
}

}  // namespace gustmc
