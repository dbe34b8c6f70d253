// The block engine: layout, padding, thread- and block-size independence, sub-ranges, the
// double-buffered hand-off (order, failures, cancellation), on a generator whose every value is a
// known function of (seed, component, realization, sample).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "gustmc/block_scheduler.hpp"
#include "gustmc/generator_factory.hpp"
#include "gustmc/pattern_ensemble.hpp"
#include "gustmc/error.hpp"
#if __has_include("gustmc/sos_ensemble.hpp")
#include "gustmc/sos_ensemble.hpp"
#endif

namespace gustmc {
namespace {

const std::vector<Component> kComps{Component::u, Component::w, Component::r};

/// Keeps every block as [component][realization][sample] and records the calls.
struct CaptureSink final : BlockSink {
  CaptureSink(std::int64_t rows, std::int64_t samples, std::vector<Component> comps)
      : rows(rows), samples(samples), comps(std::move(comps)),
        data(this->comps.size() * rows * samples, -99.0f) {}
  void write_block(std::int64_t row, std::int64_t count, const BatchView<float>& b) override {
    calls.push_back({row, count});
    if (fail_at_call >= 0 && static_cast<int>(calls.size()) > fail_at_call)
      throw Error(Errc::io, "output.path", "disk full (simulated)");
    for (std::size_t c = 0; c < comps.size(); ++c)
      for (std::int64_t r = 0; r < count; ++r)
        for (std::int64_t n = 0; n < samples; ++n)
          data[(c * rows + row + r) * samples + n] = b[comps[c]][n * b.ld + r];
  }
  float at(std::size_t c, std::int64_t r, std::int64_t n) const {
    return data[(c * rows + r) * samples + n];
  }
  std::int64_t rows, samples;
  std::vector<Component> comps;
  std::vector<float> data;
  std::vector<std::pair<std::int64_t, std::int64_t>> calls;
  int fail_at_call = -1;
};

/// Run options: seed, first realization, count, block size, threads.
EnsembleRunOptions options(std::uint64_t seed, std::uint64_t first, std::int64_t realizations,
                           std::int64_t block, int threads) {
  EnsembleRunOptions o;
  o.seed = seed;
  o.first_realization = first;
  o.realizations = realizations;
  o.block_realizations = block;
  o.threads = threads;
  return o;
}

TEST(EnsembleBuffer, AlignedAndPaddedToTheGranule) {
  const PatternEnsemble g(kComps, 33, 5.0, 8);
  EXPECT_EQ(realization_granule(g), 16);  // lcm(8 lanes, 16 floats = 64 bytes)
  const PatternEnsemble g24(kComps, 33, 5.0, 24);
  EXPECT_EQ(realization_granule(g24), 48);
  const EnsembleBuffer b(g, 17);
  EXPECT_EQ(b.view().ld, 32);
  EXPECT_EQ(b.capacity(), 32);
  EXPECT_EQ(b.view().n_samples, 33);
  for (Component c : kComps) {
    ASSERT_NE(b.view()[c], nullptr);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(b.view()[c]) % 64, 0u);
  }
  EXPECT_EQ(b.view()[Component::v], nullptr);
  EXPECT_EQ(b.bytes(), 3u * 32 * 33 * sizeof(float));
}

TEST(GenerateParallel, EveryThreadCountGivesTheKnownValues) {
  const PatternEnsemble g(kComps, 50, 5.0, 16);
  for (int threads : {1, 2, 3, 7}) {
    EnsembleBuffer b(g, 100);
    generate_parallel(g, 42, 1000, 100, b.view(), threads);
    for (Component c : kComps)
      for (std::int64_t n = 0; n < 50; ++n)
        for (std::int64_t r = 0; r < 100; ++r)
          ASSERT_EQ(b.at(c, n, r), pattern_value(42, c, 1000 + r, n)) << threads;
  }
}

TEST(GenerateParallel, RejectsAnUnpaddedLeadingDimension) {
  const PatternEnsemble g(kComps, 10, 5.0, 16);
  EnsembleBuffer b(g, 32);
  BatchView<float> v = b.view();
  v.ld = 24;  // not a multiple of 16
  EXPECT_THROW(generate_parallel(g, 1, 0, 20, v), Error);
}

TEST(RunEnsemble, BitIdenticalWhateverBlockSizeAndThreads) {
  const std::int64_t R = 77, N = 41;
  const PatternEnsemble g(kComps, N, 5.0, 16);
  for (std::int64_t block : {1, 16, 20, 33, 77, 500})
    for (int threads : {1, 2}) {
      CaptureSink sink(R, N, kComps);
      EnsembleRunOptions o = options(9, 5, R, block, threads);
      const EnsembleRunStats st = run_ensemble(g, o, sink);
      EXPECT_EQ(st.realizations, R);
      EXPECT_EQ(st.block_realizations, std::min<std::int64_t>(block, R));
      // Blocks arrive once each, in order, covering [0, R).
      std::int64_t next = 0;
      for (auto [row, count] : sink.calls) {
        EXPECT_EQ(row, next);
        next += count;
      }
      EXPECT_EQ(next, R);
      for (std::size_t c = 0; c < kComps.size(); ++c)
        for (std::int64_t r = 0; r < R; ++r)
          for (std::int64_t n = 0; n < N; ++n)
            ASSERT_EQ(sink.at(c, r, n), pattern_value(9, kComps[c], 5 + r, n))
                << "block " << block << " threads " << threads;
      ASSERT_EQ(st.moments.size(), kComps.size());
      EXPECT_EQ(st.moments[0].count, R * N);
      // U[-0.5, 0.5): rms 1/sqrt(12) within 6 standard errors (4 * 1/sqrt(180 N R), iid values).
      EXPECT_NEAR(st.moments[0].rms(), 1 / std::sqrt(12.0), 6 * 0.5 / std::sqrt(180.0 * R * N));
    }
}

TEST(RunEnsemble, SubRangeRowsEqualThoseOfTheFullRun) {
  const PatternEnsemble g(kComps, 23, 5.0, 16);
  CaptureSink full(64, 23, kComps), part(19, 23, kComps);
  EnsembleRunOptions o;
  o.realizations = 64;
  o.block_realizations = 32;
  run_ensemble(g, o, full);
  o.first_realization = 13;
  o.realizations = 19;
  o.block_realizations = 5;
  run_ensemble(g, o, part);
  for (std::size_t c = 0; c < kComps.size(); ++c)
    for (std::int64_t r = 0; r < 19; ++r)
      for (std::int64_t n = 0; n < 23; ++n) ASSERT_EQ(part.at(c, r, n), full.at(c, 13 + r, n));
}

TEST(RunEnsemble, SinkFailureIsRethrownAndStopsTheRun) {
  const PatternEnsemble g(kComps, 8, 5.0, 16);
  CaptureSink sink(200, 8, kComps);
  sink.fail_at_call = 2;
  EnsembleRunOptions o;
  o.realizations = 200;
  o.block_realizations = 10;
  try {
    run_ensemble(g, o, sink);
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Errc::io);
    EXPECT_NE(std::string(e.what()).find("disk full"), std::string::npos);
  }
  EXPECT_LE(sink.calls.size(), 3u);  // nothing written after the failure
}

TEST(RunEnsemble, CancelStopsBeforeTheNextBlock) {
  const PatternEnsemble g(kComps, 8, 5.0, 16);
  CaptureSink sink(1000, 8, kComps);
  std::atomic<bool> cancel{false};
  EnsembleRunOptions o;
  o.realizations = 1000;
  o.block_realizations = 10;
  o.cancel = &cancel;
  int blocks = 0;
  o.progress = [&](std::int64_t, std::int64_t) {
    if (++blocks == 3) cancel = true;
  };
  EXPECT_THROW(run_ensemble(g, o, sink), Error);
  EXPECT_LE(sink.calls.size(), 4u);
}

TEST(RunEnsemble, ProgressEndsAtTheTotal) {
  const PatternEnsemble g(kComps, 8, 5.0, 16);
  CaptureSink sink(50, 8, kComps);
  EnsembleRunOptions o;
  o.realizations = 50;
  o.block_realizations = 16;
  std::int64_t last = -1, total = 0;
  o.progress = [&](std::int64_t done, std::int64_t t) {
    EXPECT_GE(done, last);
    last = done;
    total = t;
  };
  run_ensemble(g, o, sink);
  EXPECT_EQ(last, 50);
  EXPECT_EQ(total, 50);
}

/// Records prepare_granule calls (from the generating threads) of a sink that reads the block and
/// checks, at write_block, that they covered the block's realizations exactly once with final
/// values.
struct PrepareSink final : BlockSink, GranuleConsumer {
  PrepareSink(std::uint64_t seed, std::uint64_t first, std::vector<Component> comps)
      : seed(seed), first(first), comps(std::move(comps)) {}
  GranuleConsumer* granule_consumer() override { return this; }
  void prepare_granule(const GranuleSpan& span, const BatchView<float>& b) override {
    const std::int64_t row = span.row, begin = span.begin, end = span.end;
    bool values_ok = true;
    for (Component c : comps)
      for (std::int64_t n = 0; n < b.n_samples; ++n)
        for (std::int64_t r = begin; r < end; ++r)
          values_ok &= b[c][n * b.ld + (r - begin)] ==
                       pattern_value(seed, c, first + static_cast<std::uint64_t>(row + r), n);
    std::lock_guard lock(mutex);
    pending.push_back({row, begin, end});
    all_values_final &= values_ok;
  }
  void write_block(std::int64_t row, std::int64_t count, const BatchView<float>&) override {
    std::lock_guard lock(mutex);
    std::vector<int> hits(static_cast<std::size_t>(count), 0);
    std::vector<Range> rest;
    for (const Range& p : pending) {
      if (p.row != row) {
        rest.push_back(p);  // the next block, prepared while this one is written
        continue;
      }
      for (std::int64_t r = p.begin; r < p.end; ++r)
        if (r >= 0 && r < count) ++hits[static_cast<std::size_t>(r)];
        else out_of_block = true;
    }
    pending = rest;
    once_each &= std::all_of(hits.begin(), hits.end(), [](int h) { return h == 1; });
    ++blocks;
  }
  struct Range {
    std::int64_t row, begin, end;
  };
  std::uint64_t seed, first;
  std::vector<Component> comps;
  std::mutex mutex;
  std::vector<Range> pending;
  bool all_values_final = true, once_each = true, out_of_block = false;
  int blocks = 0;
};

TEST(RunEnsemble, PrepareGranuleSeesEveryRealizationOnceFinalAndBeforeItsBlock) {
  const PatternEnsemble g(kComps, 37, 5.0, 16);
  for (std::int64_t block : {1, 16, 20, 48, 77})
    for (int threads : {1, 2, 3}) {
      PrepareSink sink(4, 7, kComps);
      EnsembleRunOptions o = options(4, 7, 77, block, threads);
      run_ensemble(g, o, sink);
      EXPECT_TRUE(sink.all_values_final) << block << " " << threads;
      EXPECT_TRUE(sink.once_each) << block << " " << threads;
      EXPECT_FALSE(sink.out_of_block) << block << " " << threads;
      EXPECT_TRUE(sink.pending.empty()) << block << " " << threads;
      EXPECT_EQ(sink.blocks, (77 + block - 1) / block);
    }
}

TEST(RunEnsemble, MomentsAreTheOrderedSumsWhateverThreadsAndBlocks) {
  // The definition: per realization, float64 sums in sample order; the realizations' sums added
  // in realization order. Any other order changes the last bits, so equality is the test.
  const std::int64_t R = 77, N = 41;
  const PatternEnsemble g(kComps, N, 5.0, 16);
  for (std::size_t c = 0; c < kComps.size(); ++c) {
    double sum = 0, sum_squares = 0;
    for (std::int64_t r = 0; r < R; ++r) {
      double a = 0, b = 0;
      for (std::int64_t n = 0; n < N; ++n) {
        const double v = pattern_value(9, kComps[c], 5 + static_cast<std::uint64_t>(r), n);
        a += v;
        b += v * v;
      }
      sum += a;
      sum_squares += b;
    }
    for (std::int64_t block : {1, 16, 20, 77})
      for (int threads : {1, 2}) {
        CaptureSink sink(R, N, kComps);
        EnsembleRunOptions o = options(9, 5, R, block, threads);
        const EnsembleRunStats st = run_ensemble(g, o, sink);
        EXPECT_EQ(st.moments[c].sum, sum) << block << " " << threads;
        EXPECT_EQ(st.moments[c].sum_squares, sum_squares) << block << " " << threads;
        EXPECT_EQ(st.moments[c].count, R * N);
      }
  }
}

/// Takes the engine's row copies (row_destination) for realizations below `wanted`.
struct RowSink final : BlockSink, GranuleConsumer {
  RowSink(std::int64_t rows, std::int64_t samples, std::vector<Component> comps, std::int64_t wanted)
      : samples(samples), comps(std::move(comps)), wanted(wanted),
        data(this->comps.size() * rows * samples, -99.0f) {}
  GranuleConsumer* granule_consumer() override { return this; }
  void prepare_granule(const GranuleSpan&, const BatchView<float>&) override {}
  float* row_destination(const GranuleSpan& span, std::int64_t r, Component c) override {
    const std::int64_t row = span.row;
    const auto it = std::find(comps.begin(), comps.end(), c);
    if (it == comps.end() || row + r >= wanted) return nullptr;
    return data.data() + ((it - comps.begin()) * wanted + row + r) * samples;
  }
  void write_block(std::int64_t, std::int64_t, const BatchView<float>&) override {}
  std::int64_t samples;
  std::vector<Component> comps;
  std::int64_t wanted;
  std::vector<float> data;
};

TEST(RunEnsemble, RowDestinationsGetTheRowsAndTheFusedMomentsKeepTheirBits) {
  // 41 samples: two 16 x 16 tiles and a tail; 77 realizations: a partial last granule; rows
  // wanted for the first 70 only (the others are not copied anywhere).
  const std::int64_t R = 77, N = 41, wanted = 70;
  const PatternEnsemble g(kComps, N, 5.0, 16);
  for (std::int64_t block : {16, 20, 77})
    for (int threads : {1, 2}) {
      RowSink rows(R, N, kComps, wanted);
      CaptureSink plain(R, N, kComps);
      EnsembleRunOptions o = options(9, 5, R, block, threads);
      const EnsembleRunStats a = run_ensemble(g, o, rows), b = run_ensemble(g, o, plain);
      for (std::size_t c = 0; c < kComps.size(); ++c) {
        EXPECT_EQ(a.moments[c].sum, b.moments[c].sum) << block << " " << threads;
        EXPECT_EQ(a.moments[c].sum_squares, b.moments[c].sum_squares) << block << " " << threads;
        for (std::int64_t r = 0; r < wanted; ++r)
          for (std::int64_t n = 0; n < N; ++n)
            ASSERT_EQ(rows.data[(c * wanted + r) * N + n], pattern_value(9, kComps[c], 5 + r, n))
                << block << " " << threads << " r " << r;
      }
    }
}

/// A sink that never reads the block: rows through row_destination, prepare_granule checked
/// against the pattern (lane i = realization row + begin + i) and counted, the block's values
/// ignored. Its views must be the generating threads' granule buffers (ld = the granule, 16),
/// never slices of the block.
struct GranuleSink final : BlockSink, GranuleConsumer {
  GranuleSink(std::int64_t rows, std::int64_t samples, std::vector<Component> comps,
              std::uint64_t seed, std::uint64_t first)
      : samples(samples), comps(std::move(comps)), seed(seed), first(first),
        data(this->comps.size() * rows * samples, -99.0f), prepared(rows, 0) {}
  SinkCapabilities capabilities() const override {
    SinkCapabilities caps;
    caps.reads_block = false;
    return caps;
  }
  GranuleConsumer* granule_consumer() override { return this; }
  float* row_destination(const GranuleSpan& span, std::int64_t r, Component c) override {
    const std::int64_t row = span.row;
    const auto it = std::find(comps.begin(), comps.end(), c);
    const std::int64_t rows = static_cast<std::int64_t>(prepared.size());
    if (it == comps.end() || row + r >= rows) return nullptr;
    return data.data() + ((it - comps.begin()) * rows + row + r) * samples;
  }
  void prepare_granule(const GranuleSpan& span, const BatchView<float>& g) override {
    const std::int64_t row = span.row, rows = span.rows, begin = span.begin, end = span.end;
    if (g.ld != 16) block_view_seen = true;
    bool ok = end > begin && end <= rows && g.n_samples == samples;
    for (Component c : comps)
      for (std::int64_t n = 0; n < g.n_samples; ++n)
        for (std::int64_t i = 0; i < end - begin; ++i)
          ok &= g[c][n * g.ld + i] ==
                pattern_value(seed, c, first + static_cast<std::uint64_t>(row + begin + i), n);
    std::lock_guard lock(mutex);
    values_ok &= ok;
    for (std::int64_t r = begin; r < end; ++r) ++prepared[static_cast<std::size_t>(row + r)];
  }
  void write_block(std::int64_t row, std::int64_t count, const BatchView<float>&) override {
    std::lock_guard lock(mutex);
    for (std::int64_t r = row; r < row + count; ++r)
      before_write &= prepared[static_cast<std::size_t>(r)] == 1;
  }
  std::int64_t samples;
  std::vector<Component> comps;
  std::uint64_t seed, first;
  std::vector<float> data;
  std::vector<int> prepared;
  std::mutex mutex;
  bool values_ok = true, before_write = true, block_view_seen = false;
};

TEST(RunEnsemble, SinksThatDoNotReadTheBlockGetGranulesAndTheSameBits) {
  // 41 samples (two 16 x 16 tiles and a tail), 77 realizations (a partial last granule).
  const std::int64_t R = 77, N = 41;
  const PatternEnsemble g(kComps, N, 5.0, 16);
  for (std::int64_t block : {16, 20, 77})
    for (int threads : {1, 2, 3}) {
      GranuleSink granules(R, N, kComps, 9, 5);
      CaptureSink plain(R, N, kComps);
      EnsembleRunOptions o = options(9, 5, R, block, threads);
      const EnsembleRunStats a = run_ensemble(g, o, granules), b = run_ensemble(g, o, plain);
      EXPECT_FALSE(granules.block_view_seen);
      EXPECT_TRUE(granules.values_ok) << block << " " << threads;
      EXPECT_TRUE(granules.before_write) << block << " " << threads;
      EXPECT_TRUE(std::all_of(granules.prepared.begin(), granules.prepared.end(),
                              [](int n) { return n == 1; }));
      for (std::size_t c = 0; c < kComps.size(); ++c) {
        EXPECT_EQ(a.moments[c].sum, b.moments[c].sum) << block << " " << threads;
        EXPECT_EQ(a.moments[c].sum_squares, b.moments[c].sum_squares) << block << " " << threads;
        for (std::int64_t r = 0; r < R; ++r)
          for (std::int64_t n = 0; n < N; ++n)
            ASSERT_EQ(granules.data[(c * R + r) * N + n], plain.at(c, r, n))
                << block << " " << threads << " r " << r;
      }
    }
}

TEST(RunEnsemble, ProgressOnTheCallingThreadAfterEachBlock) {
  const PatternEnsemble g(kComps, 8, 5.0, 16);
  CaptureSink sink(100, 8, kComps);
  EnsembleRunOptions o;
  o.realizations = 100;
  o.block_realizations = 16;
  o.threads = 2;
  const auto caller = std::this_thread::get_id();
  bool on_caller = true;
  std::vector<std::int64_t> done;
  o.progress = [&](std::int64_t d, std::int64_t) {
    on_caller &= std::this_thread::get_id() == caller;
    // Realizations generated: at most the two block buffers ahead of the rows written.
    EXPECT_LE(d, static_cast<std::int64_t>(sink.calls.size() + 2) * 16);
    done.push_back(d);
  };
  run_ensemble(g, o, sink);
  EXPECT_TRUE(on_caller);
  ASSERT_FALSE(done.empty());
  EXPECT_EQ(done.back(), 100);
  EXPECT_TRUE(std::is_sorted(done.begin(), done.end()));
}

TEST(AutoBlock, WholeChunksAndEnoughWorkPerThread) {
  const PatternEnsemble g(kComps, 25000, 4.0, 16);
  const std::int64_t b = auto_block_realizations(g, 32, 2);
  EXPECT_EQ(b % 32, 0);
  EXPECT_GE(b, 2 * 2 * 16);
  EXPECT_GE(b * 25000 * 3 * 4, 32 << 20);
}

#if __has_include("gustmc/sos_ensemble.hpp")
// The real SoS plan through the engine: the same bits whatever threads, blocks and sub-range.
TEST(RunEnsemble, SosPlanIsBitIdenticalAcrossThreadsBlocksAndSubRanges) {
  TurbulenceInput in;
  in.probability = 1e-3;
  SosEnsembleConfig cfg;
  cfg.turbulence = turbulence_parameters(in);
  cfg.components = {Component::u, Component::w};
  cfg.grid.dx_ft = 5.0;
  cfg.grid.samples = 300;
  cfg.kernel = SosKernel::rotation;
  const SosEnsemble g(cfg);
  auto run = [&](std::uint64_t first, std::int64_t count, std::int64_t block, int threads) {
    CaptureSink sink(count, 300, cfg.components);
    EnsembleRunOptions o = options(3, first, count, block, threads);
    run_ensemble(g, o, sink);
    return sink;
  };
  const CaptureSink a = run(0, 96, 96, 1), b = run(0, 96, 17, 2), c = run(40, 30, 7, 2);
  EXPECT_EQ(std::memcmp(a.data.data(), b.data.data(), a.data.size() * sizeof(float)), 0);
  for (std::size_t k = 0; k < 2; ++k)
    for (std::int64_t r = 0; r < 30; ++r)
      for (std::int64_t n = 0; n < 300; ++n) ASSERT_EQ(c.at(k, r, n), a.at(k, 40 + r, n));
}

// generate_pieces (the streamed in-situ path): every kernel but beal-small-angle, in pieces of
// 256 and 768 samples of a record that is not a multiple of them, with 199 terms (two chunks of
// 128, the second accumulated), randomized and fixed frequencies: generate()'s bits.
TEST(SosEnsemble, PiecesGiveTheBitsOfTheWholeRecord) {
  TurbulenceInput in;
  in.probability = 1e-3;
  for (std::string kernel : {"reinsch", "rotation", "exact-simd", "exact-libm", "chebyshev-fp64"})
    for (std::string mode : {"randomized", "fixed"}) {
      SCOPED_TRACE(kernel + " " + mode);
      SosEnsembleConfig cfg;
      cfg.turbulence = turbulence_parameters(in);
      cfg.components = {Component::u, Component::w};
      cfg.grid.dx_ft = 4.0;
      cfg.grid.samples = 1800;
      cfg.kernel = parse_sos_kernel(kernel);
      cfg.frequency_mode = parse_frequency_mode(mode);
      cfg.segmentation.fraction = 1.0 / 200.0;
      const SosEnsemble g(cfg);
      ASSERT_TRUE(g.generates_pieces());
      const std::int64_t count = 20;
      EnsembleBuffer whole(g, count);
      g.generate(9, 64, count, whole.view());
      for (std::int64_t piece : {256, 768}) {
        EnsembleBuffer buf(g, count);
        BatchView<float> v = buf.view();
        v.n_samples = piece;
        std::int64_t next = 0;
        std::vector<Component> seen;
        g.generate_pieces(9, 64, count, v, piece, [&](const std::vector<Component>& group, std::int64_t n0, std::int64_t n) {
          ASSERT_EQ(group.size(), 1u);
          if (n0 == 0) seen.push_back(group[0]), next = 0;
          ASSERT_EQ(n0, next);
          next = n0 + n;
          for (std::int64_t k = 0; k < n; ++k)
            for (std::int64_t r = 0; r < count; ++r)
              ASSERT_EQ(v[group[0]][k * v.ld + r], whole.view()[group[0]][(n0 + k) * v.ld + r])
                  << "piece " << piece << " sample " << n0 + k << " realization " << r;
        });
        EXPECT_EQ(next, 1800);
        EXPECT_EQ(seen, cfg.components);
      }
    }
  SosEnsembleConfig beal;
  beal.grid = beal_1993_grid;
  beal.turbulence = turbulence_parameters(in);
  beal.kernel = SosKernel::beal_small_angle;
  EXPECT_FALSE(SosEnsemble(beal).generates_pieces());
}
#endif

}  // namespace
}  // namespace gustmc

#include "gustmc/progress.hpp"

namespace gustmc {
namespace {

TEST(Progress, LineHasFractionCountRateAndEta) {
  const std::string s = ProgressReporter::format(250, 1000, 2.0, 10);
  EXPECT_NE(s.find("[###-------]"), std::string::npos) << s;  // 2.5 of 10 rounds to 3
  EXPECT_NE(s.find(" 25.0 %"), std::string::npos) << s;
  EXPECT_NE(s.find("250/1000 realizations"), std::string::npos) << s;
  EXPECT_NE(s.find("125.0 /s"), std::string::npos) << s;
  EXPECT_NE(s.find("ETA 6.0 s"), std::string::npos) << s;
  EXPECT_NE(ProgressReporter::format(0, 10, 0.0, 0).find("ETA ?"), std::string::npos);
}

TEST(Progress, QuietWritesNothing) {
  std::FILE* f = std::tmpfile();
  ProgressReporter quiet(10, f, ProgressReporter::Mode::quiet);
  quiet.update(5);
  quiet.finish(10);
  EXPECT_EQ(std::ftell(f), 0);
  std::fclose(f);
}

// Plain lines (stderr not a terminal): one at every tenth of the run and at least every interval.
TEST(Progress, LinesAtEveryTenthAndEveryInterval) {
  EXPECT_TRUE(ProgressReporter::line_due(0, -1, 1500, 0.0, 30.0));  // the first line
  EXPECT_FALSE(ProgressReporter::line_due(149, 0, 1500, 0.0, 30.0));
  EXPECT_TRUE(ProgressReporter::line_due(150, 0, 1500, 0.0, 30.0));   // 10 %
  EXPECT_FALSE(ProgressReporter::line_due(299, 150, 1500, 29.9, 30.0));
  EXPECT_TRUE(ProgressReporter::line_due(299, 150, 1500, 30.0, 30.0));  // 30 s without a line
  EXPECT_TRUE(ProgressReporter::line_due(1500, 1499, 1500, 0.0, 30.0));
  std::FILE* f = std::tmpfile();
  {
    ProgressReporter lines(1500, f, ProgressReporter::Mode::lines, 3600.0);
    for (std::int64_t d = 0; d <= 1500; d += 50) lines.update(d);
    lines.finish(1500);
  }
  std::rewind(f);
  int n = 0;
  for (int ch; (ch = std::fgetc(f)) != EOF;) n += ch == '\n';
  EXPECT_EQ(n, 11);  // 0 %, 10 %, ..., 100 %
  std::fclose(f);
}

// The bar is redrawn by the reporter's own thread while no progress arrives (a long block).
TEST(Progress, BarRedrawnWhileNothingIsReported) {
  std::FILE* f = std::tmpfile();
  {
    ProgressReporter bar(10, f, ProgressReporter::Mode::bar, 30.0, 0.02);
    bar.update(1);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    bar.finish(10);
  }
  std::rewind(f);
  int draws = 0;
  for (int ch; (ch = std::fgetc(f)) != EOF;) draws += ch == '\r';
  EXPECT_GE(draws, 4);  // about 15 ticks in 0.3 s, and the update's and the final draws
  std::fclose(f);
}

/// A generator that takes `delay` per call, around the pattern (a block that takes long).
struct SlowPattern final : EnsembleGenerator {
  SlowPattern(std::vector<Component> comps, std::int64_t samples, std::chrono::milliseconds delay)
      : inner(std::move(comps), samples, 5.0, 16), delay(delay) {}
  std::vector<Component> components() const override { return inner.components(); }
  std::int64_t samples() const override { return inner.samples(); }
  double dx_ft() const override { return inner.dx_ft(); }
  int lane_multiple() const override { return inner.lane_multiple(); }
  Method method() const override { return inner.method(); }
  EnsembleDescription description() const override { return inner.description(); }
  std::string backend() const override { return inner.backend(); }
  void generate(std::uint64_t seed, std::uint64_t first, std::int64_t count,
                const BatchView<float>& out) const override {
    std::this_thread::sleep_for(delay);
    inner.generate(seed, first, count, out);
  }
  std::vector<Attribute> attributes() const override { return inner.attributes(); }
  PatternEnsemble inner;
  std::chrono::milliseconds delay;
};

// One block of 1,000 realizations that takes about 2 s: progress still arrives every half second,
// counting the granules generated, before the block is written.
TEST(RunEnsemble, ProgressWithinALongBlock) {
  const SlowPattern g(kComps, 8, std::chrono::milliseconds(30));
  CaptureSink sink(1008, 8, kComps);
  EnsembleRunOptions o;
  o.realizations = 1000;
  o.block_realizations = 1008;
  o.threads = 1;
  std::vector<std::int64_t> before_write;
  o.progress = [&](std::int64_t d, std::int64_t) {
    if (sink.calls.empty()) before_write.push_back(d);
  };
  run_ensemble(g, o, sink);
  ASSERT_EQ(sink.calls.size(), 1u);
  EXPECT_GE(before_write.size(), 2u);  // 63 granules x 30 ms: about 4 ticks
  EXPECT_TRUE(std::is_sorted(before_write.begin(), before_write.end()));
  ASSERT_FALSE(before_write.empty());
  EXPECT_GT(before_write.back(), 0);
  EXPECT_LT(before_write.front(), 1000);
}

}  // namespace
}  // namespace gustmc
