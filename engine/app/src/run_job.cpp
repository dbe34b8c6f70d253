// The `gustmc run` job: the file's writer and provenance around run_ensemble, the in-situ analysis
// beside it, and the statistics-only path on a device backend.
#include "gustmc/run_job.hpp"

#include <sys/statvfs.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <memory>

#include "gustmc/analysis_file.hpp"
#include "gustmc/ensemble_analysis.hpp"
#include "gustmc/ensemble_file.hpp"
#include "gustmc/error.hpp"
#include "gustmc/generator_factory.hpp"
#include "gustmc/provenance.hpp"

namespace gustmc {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Hdf5WriterOptions writer_options(const RunConfig& config, const EnsembleGenerator& generator,
                                 std::int64_t stored) {
  Hdf5WriterOptions wo;
  wo.path = config.output.path;
  wo.components = generator.components();
  wo.realizations = stored;
  wo.samples = generator.samples();
  wo.chunk_mib = config.output.chunk_mib;
  wo.compression = config.output.compression;
  wo.deflate_level = config.output.deflate_level;
  wo.shuffle = config.output.shuffle;
  wo.fsync = config.output.fsync;
  wo.force = config.output.force;
  wo.row_multiple = realization_granule(generator);
  return wo;
}

EnsembleRunOptions run_options(const RunConfig& config, const EnsembleGenerator& generator,
                               const Hdf5EnsembleWriter& writer, const std::atomic<bool>* cancel,
                               std::function<void(std::int64_t, std::int64_t)> progress) {
  EnsembleRunOptions ro;
  ro.seed = config.seed;
  ro.first_realization = config.first_realization;
  ro.realizations = config.realizations;
  ro.block_realizations = config.block_realizations > 0
                              ? config.block_realizations
                              : auto_block_realizations(generator, writer.chunk_rows(), config.threads);
  ro.threads = config.threads;
  ro.cancel = cancel;
  ro.progress = std::move(progress);
  return ro;
}

/// units, sigma_target, sigma_hat and mean_hat of every component dataset.
void write_sigma_attributes(Hdf5EnsembleWriter& writer, const std::vector<Component>& components,
                            const std::vector<double>& targets, EnsembleWriteSummary& out) {
  for (const ComponentMoments& m : out.stats.moments) {
    const auto it = std::find(components.begin(), components.end(), m.component);
    const double target = targets[static_cast<std::size_t>(it - components.begin())];
    out.sigma_target.push_back(target);
    writer.write_component_attributes(m.component, {{"units", std::string(component_unit(m.component))},
                                                    {"sigma_target", target},
                                                    {"sigma_hat", m.rms()},
                                                    {"mean_hat", m.mean()}});
  }
}

/// output.store = statistics on a device backend: the first max(output.keep_histories, 1)
/// realizations through write_ensemble_hdf5 as on the CPU (their histories come to the host
/// through generate() anyway: stored, loads histories written, analysed by `analysis` on the
/// host), the rest analysed on the device and merged into `analysis` in order before
/// extras.before_commit writes /analysis. The file's run_realizations and the components'
/// sigma_hat / mean_hat then cover the whole run, as on the CPU.
EnsembleWriteSummary write_with_device_analysis(const RunConfig& config, const EnsembleGenerator& generator,
                                                const DeviceBackend& device, EnsembleAnalysis& analysis,
                                                const std::atomic<bool>* cancel,
                                                std::function<void(std::int64_t, std::int64_t)> progress,
                                                const EnsembleWriteExtras& extras) {
  const std::int64_t R = config.realizations;
  // run_ensemble needs one realization at least: the host part is never empty.
  const std::int64_t head = std::clamp<std::int64_t>(config.output.keep_histories, 1, R);
  // Plans and device buffers before the file exists: a failure here leaves nothing behind.
  const std::unique_ptr<DeviceAnalysisPlan> plan =
      device.plan_analysis(generator, analysis.channels(), analysis.loads());
  const std::vector<Component> comps = generator.components();
  std::vector<ComponentMoments> moments;
  for (Component c : comps) moments.push_back({c});
  double device_s = 0;

  RunConfig host = config;
  host.realizations = head;
  EnsembleWriteExtras x = extras;
  x.before_commit = [&](std::int64_t file_id) {
    const auto t0 = std::chrono::steady_clock::now();
    plan->run(config.seed, config.first_realization + std::uint64_t(head), head, R - head,
              [&](std::int64_t index, std::int64_t count, const std::vector<const RecordStatistics*>& r) {
                analysis.add_records(count, generator.samples(), r);
                for (std::size_t j = 0; j < comps.size(); ++j)  // the engine's moments, whole records
                  for (std::int64_t i = 0; i < count; ++i) {
                    moments[j].sum += r[j][i].s1;
                    moments[j].sum_squares += r[j][i].s2;
                    moments[j].count += generator.samples();
                  }
                if (progress) progress(index + count, R);
              },
              cancel);
    device_s = seconds_since(t0);
    // What write_ensemble_hdf5 recorded for the host part only, now for the whole run.
    write_file_attributes(file_id, {{"run_realizations", R}, {"device_analysis_realizations", R - head}});
    for (std::size_t j = 0; j < comps.size(); ++j) {
      const ComponentStatistics& cs = analysis.channels()[j];
      write_dataset_attributes(file_id, comps[j], {{"sigma_hat", cs.sigma_hat()}, {"mean_hat", cs.mean()}});
    }
    if (extras.before_commit) extras.before_commit(file_id);
  };
  EnsembleWriteSummary out = write_ensemble_hdf5(
      host, generator, cancel,
      [&progress, R](std::int64_t done, std::int64_t) {
        if (progress) progress(done, R);
      },
      x);
  out.stats.realizations = R;
  out.stats.wall_s += device_s;
  out.stats.generate_s += device_s;
  for (ComponentMoments& m : out.stats.moments)
    for (const ComponentMoments& d : moments)
      if (d.component == m.component) {
        m.sum += d.sum;
        m.sum_squares += d.sum_squares;
        m.count += d.count;
      }
  return out;
}

/// Bytes readable from a /proc or /sys file holding one number ("max" or missing: -1).
double number_in_file(const char* path) {
  std::ifstream in(path);
  double v = -1;
  if (!(in >> v)) return -1;
  return v;
}

/// The memory a new process may take: MemAvailable, and the cgroup v2 limit less its usage.
double available_memory_bytes() {
  double avail = -1;
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  double kib = 0;
  std::string unit;
  while (meminfo >> key >> kib >> unit)
    if (key == "MemAvailable:") avail = kib * 1024;
  const double limit = number_in_file("/sys/fs/cgroup/memory.max");
  const double used = number_in_file("/sys/fs/cgroup/memory.current");
  if (limit > 0 && used >= 0 && (avail < 0 || limit - used < avail)) avail = limit - used;
  return avail;
}

std::string megabytes(double bytes) {
  char b[64];
  if (bytes >= 1e12) std::snprintf(b, sizeof b, "%.3g TB", bytes / 1e12);
  else if (bytes >= 1e9) std::snprintf(b, sizeof b, "%.3g GB", bytes / 1e9);
  else std::snprintf(b, sizeof b, "%.3g MB", bytes / 1e6);
  return b;
}

}  // namespace

RunEstimate estimate_run(const RunConfig& config, const EnsembleGenerator& generator) {
  RunEstimate e;
  const double N = double(generator.samples());
  const std::vector<Component> comps = generator.components();
  const double C = double(comps.size());
  const bool statistics_only = config.output.store == OutputSettings::Store::statistics;
  e.stored_realizations = config.analysis.enabled && statistics_only ? config.output.keep_histories
                                                                      : config.realizations;
  const Hdf5WriterOptions wo = writer_options(config, generator, e.stored_realizations);
  const auto [chunk_rows, chunk_columns] = Hdf5EnsembleWriter::chunk_shape(wo);
  e.threads = run_threads(config.threads);
  e.block_realizations = config.block_realizations > 0
                             ? config.block_realizations
                             : auto_block_realizations(generator, chunk_rows, config.threads);
  e.block_realizations = std::min(e.block_realizations, config.realizations);
  const double R = double(config.realizations), S = double(e.stored_realizations);
  e.samples = R * N * C;
  for (const ComponentDescription& d : generator.description().components)
    if (d.sos) e.term_samples += double(d.sos->terms) * N * R;

  // The datasets: whole chunks (an edge chunk is stored whole), 4 KiB-aligned when written
  // directly, each chunk's index entry.
  double file = 0;
  if (S > 0) {
    const double cr = double(chunk_rows), cc = double(chunk_columns);
    const double chunks = std::ceil(S / cr) * std::ceil(N / cc);
    file += C * chunks * (cr * cc * 4 + 4096 + 64);
  }
  // /loads: chunks of ~4 MiB of whole rows (LoadsHistoryWriter), per output.
  double outputs = 0, block_outputs = 0;
  if (config.analysis.enabled) {
    const std::optional<LoadsModel> loads = make_loads_model(config.loads, generator.description());
    if (loads) {
      outputs = loads->system.n_outputs;
      block_outputs = outputs;
      if (loads->store_histories && S > 0) {
        const double lr = std::clamp(std::floor(double(std::int64_t{4} << 20) / (4 * N)), 1.0, S);
        file += outputs * std::ceil(S / lr) * (lr * N * 4 + 64);
      }
    }
    // /analysis: per channel its spectra, autocovariance, levels and per-realization sigma, and
    // the headers of its ~40 small datasets.
    const double channels = C + outputs;
    const double bins = double(config.analysis.welch_segment / 2 + 1);
    file += channels * (8 * (6 * bins + 3 * double(config.analysis.max_lag + 1) +
                             30 * double(config.analysis.levels_sigma.size()) + R) +
                        40 * 300.0);
  }
  file += 64e3;  // root and generator attributes, segment tables, superblock, B-tree nodes
  e.file_bytes = file;

  // Two chunk-shaped staging blocks and one granule buffer per thread (C components), two
  // blocks of loads responses, the chunk cache of a partly written chunk per component.
  const double B = double(e.block_realizations);
  e.memory_bytes = (2 * B + 16.0 * e.threads) * N * C * 4 + 2 * B * N * block_outputs * 4 +
                   (S > 0 ? C * double(chunk_rows) * double(chunk_columns) * 4 : 0);
  return e;
}

void check_run_limits(const RunConfig& config, const RunEstimate& e) {
  // The output's file system: the temporary file needs the whole size (an existing output is
  // freed only by the rename).
  if (config.output.compression == Compression::none) {
    namespace fs = std::filesystem;
    fs::path dir = fs::path(config.output.path).parent_path();
    if (dir.empty()) dir = ".";
    struct statvfs st {};
    if (::statvfs(dir.c_str(), &st) == 0) {
      const double free_bytes = double(st.f_bavail) * double(st.f_frsize);
      if (e.file_bytes > free_bytes)
        throw Error(Errc::invalid_input, "run.realizations",
                    std::to_string(config.realizations) + " realizations need a file of about " +
                        megabytes(e.file_bytes) + " (estimate), more than the " +
                        megabytes(free_bytes) + " free on the file system of '" + dir.string() +
                        "' (output.path)");
    }
  }
  const double avail = available_memory_bytes();
  if (avail > 0 && e.memory_bytes > avail) {
    // The key to change: the record length when even the smallest blocks do not fit.
    const bool record = config.block_realizations == 0 || e.memory_bytes > 2 * avail;
    throw Error(Errc::invalid_input, record ? "run.length_ft" : "run.block_realizations",
                "the run's buffers need about " + megabytes(e.memory_bytes) +
                    " of memory (estimate: blocks of " + std::to_string(e.block_realizations) +
                    " realizations, " + std::to_string(e.threads) + " threads), more than the " +
                    megabytes(avail) + " available");
  }
}

EnsembleWriteSummary write_ensemble_hdf5(const RunConfig& config, const EnsembleGenerator& generator,
                                         const std::atomic<bool>* cancel,
                                         std::function<void(std::int64_t, std::int64_t)> progress,
                                         const EnsembleWriteExtras& extras) {
  const std::int64_t stored = extras.stored_realizations < 0
                                  ? config.realizations
                                  : std::min(extras.stored_realizations, config.realizations);
  const auto t_setup = std::chrono::steady_clock::now();
  const Hdf5WriterOptions wo = writer_options(config, generator, stored);
  Hdf5EnsembleWriter writer(wo);
  writer.write_root_attributes(ensemble_provenance_attributes(config, generator, stored));
  writer.write_root_attributes(ensemble_input_attributes(config));
  writer.write_generator_attributes(generator.attributes());
  const EnsembleRunOptions ro = run_options(config, generator, writer, cancel, std::move(progress));
  EnsembleWriteSummary out;
  out.setup_s = seconds_since(t_setup);
  // The targets integrate each component's spectrum (tens of ms each): computed beside the run
  // instead of after it, where they would be a serial tail.
  auto targets = std::async(std::launch::async, [&config, comps = wo.components] {
    std::vector<double> t;
    for (Component c : comps) t.push_back(target_sigma(config, c));
    return t;
  });
  if (extras.before_run) extras.before_run(writer.file_id());
  KeepFirstSink file_rows(writer, stored);
  std::unique_ptr<TeeSink> tee;
  if (extras.also) tee = std::make_unique<TeeSink>(file_rows, *extras.also);
  try {
    out.stats = run_ensemble(generator, ro, tee ? static_cast<BlockSink&>(*tee) : file_rows);
  } catch (...) {
    targets.wait();
    throw;
  }
  const auto t_finish = std::chrono::steady_clock::now();
  write_sigma_attributes(writer, wo.components, targets.get(), out);
  writer.write_root_attributes({{"block_realizations", out.stats.block_realizations},
                                {"chunk_rows", writer.chunk_rows()},
                                {"chunk_columns", writer.chunk_columns()}});
  out.chunk_rows = writer.chunk_rows();
  out.chunk_columns = writer.chunk_columns();
  if (extras.before_commit) extras.before_commit(writer.file_id());
  writer.commit();
  out.finish_s = seconds_since(t_finish);
  out.path = config.output.path;
  std::error_code ec;
  out.file_bytes = std::filesystem::file_size(out.path, ec);
  return out;
}

RunSummary run_with_analysis(const RunConfig& config, const EnsembleGenerator& generator,
                             const std::atomic<bool>* cancel,
                             std::function<void(std::int64_t, std::int64_t)> progress) {
  check_run_limits(config, estimate_run(config, generator));  // before any file or buffer
  RunSummary out;
  const bool statistics_only = config.output.store == OutputSettings::Store::statistics;
  if (!config.analysis.enabled) {
    out.write = write_ensemble_hdf5(config, generator, cancel, std::move(progress));
    return out;
  }
  const EnsembleDescription ensemble = generator.description();
  std::optional<LoadsModel> loads = make_loads_model(config.loads, ensemble);
  EnsembleAnalysis analysis(ensemble, config.analysis, loads);
  const std::int64_t stored = statistics_only ? config.output.keep_histories : config.realizations;
  std::unique_ptr<LoadsHistoryWriter> loads_writer;
  EnsembleWriteExtras extras;
  extras.also = &analysis;
  extras.stored_realizations = stored;
  extras.before_run = [&](std::int64_t file_id) {
    if (loads && loads->store_histories && stored > 0) {
      loads_writer = std::make_unique<LoadsHistoryWriter>(
          file_id, *loads, stored, generator.samples(),
          std::max<std::int64_t>(1, (std::int64_t{4} << 20) / (4 * generator.samples())));
      analysis.set_loads_history_sink(
          [&](std::int64_t row, std::int64_t count, const std::vector<float*>& o, std::int64_t ld) {
            loads_writer->write(row, count, o, ld);
          });
    }
  };
  extras.before_commit = [&](std::int64_t file_id) {
    loads_writer.reset();
    out.analysis = analysis.results();
    write_analysis_group(file_id, *out.analysis, "in-situ (gustmc run)");
  };
  // The device backend's statistics where the generator runs there and only statistics are kept.
  const std::shared_ptr<const DeviceBackend> device = device_backend();
  if (statistics_only && device && device->owns(generator))
    out.write = write_with_device_analysis(config, generator, *device, analysis, cancel,
                                           std::move(progress), extras);
  else
    out.write = write_ensemble_hdf5(config, generator, cancel, std::move(progress), extras);
  return out;
}

}  // namespace gustmc
