// The CUDA backend against the CPU backend (label gpu; every test skips when no device is present).
// Stated agreement (cuda_generator.hpp), checked here:
//   noise words/normals, dryden-*: identical bits to the FMA CPU archs
//   sos exact-simd / rotation / reinsch (float, double; fixed, randomized): identical bits to the
//     scalar reference (and to the FMA arch while K <= 128: one term chunk, see test_cuda_column_form)
//   sos exact-libm (__sinf): |y_cuda - y_cpu| <= A K 1.4e-6 + 2 A K^2 2^-24 (derivation in
//     test_cuda_column_form.cpp), and a wrong realization is far outside it
//   in-situ statistics: exactly the record_statistics of the same histories on the CPU
// Chunks of 256 realizations (several per call, the last one partial) exercise the two-stream pipeline.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

#include "dryden_fixtures.hpp"
#include "gustmc/cuda_generator.hpp"
#include "gustmc/dryden_ensemble.hpp"
#include "gustmc/error.hpp"
#include "gustmc/kernels/cpu_arch.hpp"
#include "gustmc/kernels/dryden_cpu.hpp"
#include "gustmc/sos_ensemble.hpp"
#include "gustmc/spectrum.hpp"

#if defined(GUSTMC_HAVE_CUDA)
#include "gustmc/kernels/cuda_dryden.hpp"
#include "gustmc/kernels/cuda_memory.hpp"
#endif

namespace {

using namespace gustmc;
using dryden_test::Batch;

#define GUSTMC_REQUIRE_GPU()                                                             \
  do {                                                                                   \
    if (!cuda_backend_available())                                                       \
      GTEST_SKIP() << "no CUDA device: " << cuda_backend_description()                   \
                   << " (this test runs in bench/gpu_check.sh on a GPU machine)";        \
  } while (0)

bool fma_arch() { return kernels::default_cpu_arch() != kernels::CpuArch::sse2; }

CudaGeneratorOptions small_chunks() {
  CudaGeneratorOptions o;
  o.chunk_realizations = 256;
  return o;
}

std::int64_t bit_mismatches(const Batch& a, const Batch& b, Component c, std::int64_t count) {
  std::int64_t bad = 0;
  for (std::int64_t s = 0; s < a.n; ++s)
    for (std::int64_t r = 0; r < count; ++r) {
      const float x = a.at(c, s, r), y = b.at(c, s, r);
      bad += std::memcmp(&x, &y, sizeof x) != 0;
    }
  return bad;
}

SosEnsembleConfig sos_config(const std::string& kernel, const std::string& precision,
                             const std::string& mode, double fraction = 0.01, double dx = 10.0) {
  SosEnsembleConfig c;
  c.turbulence = dryden_test::design_point(Model::von_karman, 5.0, 2500.0);
  c.components = {Component::u, Component::v, Component::w};
  c.segmentation.fraction = fraction;
  c.dx_ft = dx;
  c.n_samples = 1001;
  c.kernel = kernel;
  c.precision = precision;
  c.frequency_mode = mode;
  return c;
}

/// The scalar reference of every component of `g` (SosPlan with scalar_reference), ld = b.ld.
void scalar_reference(const SosEnsemble& g, const SosEnsembleConfig& cfg, std::uint64_t seed,
                      std::uint64_t first, std::int64_t count, Batch& b) {
  for (const SosPlan& p : g.plans()) {
    SosPlanOptions o = p.options();
    o.scalar_reference = true;
    const SosPlan ref(ComponentSpectrum::make(p.component(), cfg.turbulence), p.segmentation(), o);
    ref.execute(seed, first, count, b.view[p.component()], b.ld);
  }
}

TEST(GpuBackend, SosKernelsGiveTheScalarReferenceBits) {
  GUSTMC_REQUIRE_GPU();
  const std::int64_t count = 700;  // 3 chunks of 256, the last partial
  for (const char* kernel : {"exact-simd", "rotation", "reinsch"})
    for (const char* prec : {"float", "double"})
      for (const char* mode : {"fixed", "randomized"}) {
        const SosEnsembleConfig cfg = sos_config(kernel, prec, mode);
        auto cpu = std::make_shared<SosEnsemble>(cfg);
        auto gpu = make_cuda_generator(cpu, small_chunks());
        Batch dev(*gpu, count), ref(*gpu, count), host(*gpu, count);
        gpu->generate(17, 5000, count, dev.view);
        scalar_reference(*cpu, cfg, 17, 5000, count, ref);
        cpu->generate(17, 5000, count, host.view);
        for (Component c : cfg.components) {
          EXPECT_EQ(bit_mismatches(dev, ref, c, count), 0)
              << kernel << " " << prec << " " << mode << " " << component_name(c) << " vs scalar reference";
          if (fma_arch()) {
            EXPECT_EQ(bit_mismatches(dev, host, c, count), 0)
                << kernel << " " << prec << " " << mode << " " << component_name(c) << " vs " << cpu->backend();
          }
        }
      }
}

TEST(GpuBackend, TwoTermChunksGiveTheScalarReferenceBits) {
  GUSTMC_REQUIRE_GPU();
  const std::int64_t count = 300;
  for (const char* kernel : {"reinsch", "rotation", "exact-simd"}) {
    const SosEnsembleConfig cfg = sos_config(kernel, "float", "fixed", 0.005, 5.0);  // K = 199
    auto cpu = std::make_shared<SosEnsemble>(cfg);
    ASSERT_GT(cpu->plans().front().terms(), 128);
    auto gpu = make_cuda_generator(cpu, small_chunks());
    Batch dev(*gpu, count), ref(*gpu, count);
    gpu->generate(3, 0, count, dev.view);
    scalar_reference(*cpu, cfg, 3, 0, count, ref);
    for (Component c : cfg.components)
      EXPECT_EQ(bit_mismatches(dev, ref, c, count), 0) << kernel << " " << component_name(c);
  }
}

TEST(GpuBackend, ExactLibmWithinTheStatedBound) {
  GUSTMC_REQUIRE_GPU();
  const std::int64_t count = 512;
  const SosEnsembleConfig cfg = sos_config("exact-libm", "float", "fixed");
  auto cpu = std::make_shared<SosEnsemble>(cfg);
  auto gpu = make_cuda_generator(cpu, small_chunks());
  Batch dev(*gpu, count), host(*gpu, count), shifted(*gpu, count);
  gpu->generate(8, 100, count, dev.view);
  cpu->generate(8, 100, count, host.view);
  gpu->generate(8, 101, count, shifted.view);
  for (const SosPlan& p : cpu->plans()) {
    const double A = p.segmentation().amplitude, K = p.terms();
    const double bound = A * K * 1.4e-6 + 2 * A * K * K * 0x1p-24;
    double worst = 0, worst_shifted = 0;
    for (std::int64_t s = 0; s < dev.n; ++s)
      for (std::int64_t r = 0; r < count; ++r) {
        const Component c = p.component();
        worst = std::max(worst, std::abs(double(dev.at(c, s, r)) - host.at(c, s, r)));
        worst_shifted = std::max(worst_shifted, std::abs(double(shifted.at(c, s, r)) - host.at(c, s, r)));
      }
    EXPECT_LE(worst, bound) << component_name(p.component());
    EXPECT_GT(worst_shifted, 100 * bound) << component_name(p.component());
    RecordProperty(std::string("worst_abs_diff_") + std::string(component_name(p.component())),
                   std::to_string(worst));
  }
}

TEST(GpuBackend, DrydenGivesTheFmaArchBits) {
  GUSTMC_REQUIRE_GPU();
  const std::int64_t count = 600;
  for (DrydenFilter f : {DrydenFilter::exact, DrydenFilter::beal, DrydenFilter::vk_rational})
    for (RateMethod m : {RateMethod::differences, RateMethod::filter}) {
      DrydenEnsembleConfig cfg;
      cfg.turbulence =
          dryden_test::design_point(f == DrydenFilter::vk_rational ? Model::von_karman : Model::dryden);
      cfg.components = {Component::u, Component::v, Component::w, Component::p, Component::q, Component::r};
      cfg.filter = f;
      cfg.rate_method = m;
      cfg.tail = {40.0, 45.0, false};
      cfg.dx_ft = 10.0;
      cfg.n_samples = 1500;
      auto cpu = std::make_shared<DrydenEnsemble>(cfg);
      auto gpu = make_cuda_generator(cpu, small_chunks());
      Batch dev(*gpu, count), host(*gpu, count);
      gpu->generate(99, 1 << 20, count, dev.view);
      cpu->generate(99, 1 << 20, count, host.view);
      for (Component c : cfg.components) {
        if (fma_arch()) {
          EXPECT_EQ(bit_mismatches(dev, host, c, count), 0)
              << dryden_filter_name(f) << " " << rate_method_name(m) << " " << component_name(c);
        } else {
          double worst = 0, scale = 0;
          for (std::int64_t s = 0; s < dev.n; ++s)
            for (std::int64_t r = 0; r < count; ++r) {
              worst = std::max(worst, double(std::abs(dev.at(c, s, r) - host.at(c, s, r))));
              scale = std::max(scale, double(std::abs(host.at(c, s, r))));
            }
          EXPECT_LE(worst, 1e-4 * scale) << component_name(c);  // sse2: unfused, as the CPU archs' test
        }
      }
    }
}

#if defined(GUSTMC_HAVE_CUDA)
TEST(GpuBackend, PhiloxWordsAndNormalsIdentical) {
  GUSTMC_REQUIRE_GPU();
  namespace cu = kernels::cuda;
  const kernels::CpuArch arch = kernels::default_cpu_arch();
  kernels::NoiseFillArgs a;
  a.seed = 0xfeedfacecafebeefULL;
  a.component = 4;
  a.first_realization = (std::uint64_t(1) << 47) - 64;
  a.columns = 1024;
  a.n = 256;
  a.ld = a.columns;
  const std::size_t n = static_cast<std::size_t>(a.n * a.ld);
  std::vector<std::uint32_t> w_cpu(n), w_gpu(n);
  std::vector<float> z_cpu(n), z_gpu(n);
  kernels::philox_words_cpu(arch, a, w_cpu.data());
  kernels::normal_fill_cpu(arch, a, z_cpu.data());
  cu::DeviceArray<std::uint32_t> dw(n);
  cu::DeviceArray<float> dz(n);
  cu::StreamHandle s;
  cu::philox_words_enqueue(a, dw.get(), s.get());
  cu::normal_fill_enqueue(a, dz.get(), s.get());
  cu::stream_sync(s.get());
  cu::copy_d2h(w_gpu.data(), dw.get(), n * 4);
  cu::copy_d2h(z_gpu.data(), dz.get(), n * 4);
  EXPECT_EQ(w_cpu, w_gpu);
  if (fma_arch()) {
    EXPECT_EQ(0, std::memcmp(z_cpu.data(), z_gpu.data(), n * 4));
  }
}
#endif

TEST(GpuBackend, StatisticsEqualThoseOfTheHistories) {
  GUSTMC_REQUIRE_GPU();
  const std::int64_t count = 520;
  const std::vector<double> levels = {0.0, 2.0, 5.0, 10.0, 15.0};
  DrydenEnsembleConfig dc;
  dc.turbulence = dryden_test::design_point(Model::dryden);
  dc.components = {Component::u, Component::w, Component::q};
  dc.tail = {40.0, 45.0, false};
  dc.dx_ft = 10.0;
  dc.n_samples = 2000;
  std::vector<std::shared_ptr<const EnsembleGenerator>> cpus = {
      std::make_shared<SosEnsemble>(sos_config("reinsch", "float", "fixed")),
      std::make_shared<DrydenEnsemble>(dc)};
  for (const auto& cpu : cpus) {
    auto gpu = make_cuda_generator(cpu, small_chunks());
    Batch hist(*gpu, count);
    gpu->generate(4, 10, count, hist.view);
    const auto comps = gpu->components();
    std::vector<RecordPartials> stats(comps.size() * count);
    gpu->generate_statistics(4, 10, count, levels, stats.data());
    std::int64_t crossings = 0;
    for (std::size_t j = 0; j < comps.size(); ++j)
      for (std::int64_t r = 0; r < count; ++r) {
        RecordPartials ref;
        kernels::record_statistics<float>(hist.column(comps[j], r), hist.n, hist.ld, levels.data(),
                                          static_cast<int>(levels.size()), ref);
        const RecordPartials& got = stats[j * count + r];
        ASSERT_EQ(got.s1, ref.s1) << cpu->method() << " " << component_name(comps[j]) << " " << r;
        ASSERT_EQ(got.s2, ref.s2);
        ASSERT_EQ(got.s3, ref.s3);
        ASSERT_EQ(got.s4, ref.s4);
        ASSERT_EQ(got.max, ref.max);
        ASSERT_EQ(got.min, ref.min);
        ASSERT_EQ(got.samples, hist.n);
        for (std::size_t i = 0; i < levels.size(); ++i) {
          ASSERT_EQ(got.up[i], ref.up[i]);
          ASSERT_EQ(got.down[i], ref.down[i]);
          crossings += got.up[i];
        }
      }
    EXPECT_GT(crossings, 0) << cpu->method();
  }
}

TEST(GpuBackend, ConcurrentCallsFromThreadsMatchOneCall) {
  GUSTMC_REQUIRE_GPU();
  auto cpu = std::make_shared<SosEnsemble>(sos_config("rotation", "float", "fixed"));
  std::shared_ptr<const EnsembleGenerator> gpu = make_cuda_generator(cpu, small_chunks());
  const std::int64_t count = 4 * 512;
  Batch whole(*gpu, count), parts(*gpu, count);
  gpu->generate(6, 0, count, whole.view);
#pragma omp parallel for num_threads(4)
  for (int t = 0; t < 4; ++t) {
    BatchView<float> v = parts.view;
    for (auto& p : v.component)
      if (p != nullptr) p += t * 512;
    gpu->generate(6, static_cast<std::uint64_t>(t) * 512, 512, v);
  }
  for (Component c : gpu->components()) EXPECT_EQ(bit_mismatches(whole, parts, c, count), 0);
  EXPECT_EQ(gpu->backend(), "cuda");
  EXPECT_EQ(gpu->lane_multiple(), 256);
  EXPECT_EQ(gpu->method(), cpu->method());
  bool has_device = false;
  for (const Attribute& a : gpu->attributes()) has_device |= a.name == "cuda.device";
  EXPECT_TRUE(has_device);
}

TEST(GpuBackend, DefaultChunkingMatchesSmallChunks) {
  GUSTMC_REQUIRE_GPU();
  // default options: the chunk from the device budget (one chunk here) vs 256-realization chunks
  auto cpu = std::make_shared<SosEnsemble>(sos_config("reinsch", "float", "randomized"));
  auto big = make_cuda_generator(cpu, CudaGeneratorOptions{});
  auto small = make_cuda_generator(cpu, small_chunks());
  EXPECT_GE(big->chunk_realizations(), 256);
  EXPECT_EQ(big->chunk_realizations() % 256, 0);
  const std::int64_t count = 1000;
  Batch a(*big, count), b(*small, count);
  big->generate(12, 345, count, a.view);
  small->generate(12, 345, count, b.view);
  for (Component c : cpu->components()) EXPECT_EQ(bit_mismatches(a, b, c, count), 0);
  big->generate_device_only(12, 345, count);  // the benchmark path runs
}

TEST(GpuBackend, UnportedMethodIsRefused) {
  GUSTMC_REQUIRE_GPU();
  auto cpu = std::make_shared<SosEnsemble>(sos_config("beal-small-angle", "float", "fixed"));
  try {
    (void)make_cuda_generator(cpu);
    FAIL() << "beal-small-angle has no CUDA port";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "generator.backend");
    EXPECT_NE(std::string(e.what()).find("ported are"), std::string::npos) << e.what();
  }
}

}  // namespace
