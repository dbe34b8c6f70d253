#include "gustmc/analysis_file.hpp"

#include <fcntl.h>
#include <linux/fs.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

#include "gustmc/ensemble_buffer.hpp"
#include "gustmc/error.hpp"
#include "hdf5_support.hpp"
#include "output_target.hpp"

namespace gustmc {
namespace {

using h5::Handle;

const std::string kField = "analysis";


void put(hid_t obj, const std::string& name, double v) {
  h5::write_attribute(obj, {name, v}, false, 0, kField);
}
void put(hid_t obj, const std::string& name, std::int64_t v) {
  h5::write_attribute(obj, {name, v}, false, 0, kField);
}
void put(hid_t obj, const std::string& name, const std::string& v) {
  h5::write_attribute(obj, {name, v}, false, 0, kField);
}

void write_channel(hid_t group, const ChannelResult& c, double airspeed_fps) {
  const ChannelModel& m = c.model;
  put(group, "unit", m.unit);
  put(group, "sigma_hat", c.sigma_hat);
  put(group, "sigma_ci_lo", c.sigma_ci_lo);
  put(group, "sigma_ci_hi", c.sigma_ci_hi);
  put(group, "sigma_generated", m.sigma_expected);
  put(group, "sigma_spec", m.sigma_spec);
  put(group, "mean_hat", c.mean_hat);
  put(group, "skewness", c.skewness);
  put(group, "kurtosis", c.kurtosis);
  put(group, "band_rad_per_ft", m.band_rad_per_ft);
  put(group, "n0_rice_per_ft", m.n0_rice_per_ft());
  put(group, "n0_rice_per_s", m.n0_rice_per_ft() * airspeed_fps);
  put(group, "rho1", m.rho1);
  put(group, "skip_samples", m.skip_samples);
  put(group, "psd_bins_inside_99", c.psd_bins_inside_99);
  if (m.sos_terms > 0) {
    put(group, "sos_terms", std::int64_t{m.sos_terms});
    put(group, "sos_amplitude", m.sos_amplitude);
    put(group, "sos_tail_bound", m.sos_amplitude * m.sos_terms);
    put(group, "sos_kurtosis", 3.0 - 1.5 / m.sos_terms);
  }
  std::string w;
  for (const std::string& s : c.warnings) w += (w.empty() ? "" : "\n") + s;
  put(group, "warnings", w);
  auto vec = [&](const char* name, const auto& v) { h5::write_vector(group, name, v, kField); };
  vec("realization_sigma", c.realization_sigma);
  vec("omega_rad_per_ft", c.omega);
  vec("psd_hat", c.psd_hat);
  vec("psd_target", c.psd_target);
  vec("psd_expected", c.psd_expected);
  vec("psd_dof", c.psd_dof);
  vec("lag_ft", c.lag_ft);
  vec("acov_hat", c.acov_hat);
  vec("acov_target", c.acov_target);
  vec("level", c.levels);  // y in the channel's unit: level_sigma x sigma_generated
  {
    Handle level(H5Dopen2(group, "level", H5P_DEFAULT), H5Dclose);
    put(level.get(), "units", m.unit);
  }
  std::vector<double> level_sigma(c.levels);
  for (double& y : level_sigma) y /= m.sigma_expected;
  vec("level_sigma", level_sigma);
  vec("up", c.up);
  vec("down", c.down);
  vec("rate_up_per_ft", c.rate_up_per_ft);
  vec("rate_down_per_ft", c.rate_down_per_ft);
  auto per_s = [&](const std::vector<double>& v) {
    std::vector<double> o(v);
    for (double& x : o) x *= airspeed_fps;  // per ft of path x ft/s = per s of flight
    return o;
  };
  vec("rate_up_per_s", per_s(c.rate_up_per_ft));
  vec("rate_down_per_s", per_s(c.rate_down_per_ft));
  auto per_hour = [&](const std::vector<double>& v) {
    std::vector<double> o(v);
    for (double& x : o) x *= airspeed_fps * 3600.0;  // per ft x ft/s x 3600 s/h = per hour of flight
    return o;
  };
  vec("rate_up_per_hour", per_hour(c.rate_up_per_ft));
  vec("rate_down_per_hour", per_hour(c.rate_down_per_ft));
  vec("rate_ci_lo_per_hour", per_hour(c.rate_ci_lo_per_ft));
  vec("rate_ci_hi_per_hour", per_hour(c.rate_ci_hi_per_ft));
  vec("rate_rice_per_hour", per_hour(c.rate_rice_per_ft));
  vec("rate_discrete_per_hour", per_hour(c.rate_discrete_per_ft));
  vec("rate_ci_lo_per_ft", c.rate_ci_lo_per_ft);
  vec("rate_ci_hi_per_ft", c.rate_ci_hi_per_ft);
  vec("up_count_se", c.up_count_se);
  vec("down_count_se", c.down_count_se);
  vec("rate_rice_per_ft", c.rate_rice_per_ft);
  vec("rate_discrete_per_ft", c.rate_discrete_per_ft);
  vec("p_exceed_hat", c.p_exceed_hat);
  vec("p_exceed_pred", c.p_exceed_pred);
  vec("p_exceed_flight", c.p_exceed_flight);
  if (!c.sos_rate_error.empty()) {
    vec("sos_rate_error", c.sos_rate_error);
    vec("rate_sos_per_ft", c.rate_sos_per_ft);
    vec("rate_sos_per_hour", per_hour(c.rate_sos_per_ft));
    put(group, "sos_derivative_ratio", c.sos_derivative_ratio);
  }
  vec("record_max", c.record_max);
  vec("record_min", c.record_min);
}

void write_load_comparison(hid_t group, const LoadComparison& l) {
  put(group, "psd_sigma", l.psd_sigma);
  put(group, "psd_a_bar", l.psd_a_bar);
  put(group, "psd_n0_per_s", l.psd_n0_per_s);
  put(group, "psd_omega_max_rad_s", l.psd_omega_max_rad_s);
  put(group, "psd_n0_sampled_per_s", l.psd_n0_sampled_per_s);
  put(group, "psd_limit_increment", l.psd_limit_increment);
  put(group, "psd_design_level", l.psd_design_level);
  const std::pair<const char*, const double*> mc[] = {
      {"mc_sigma", &l.mc_sigma},         {"mc_sigma_lo", &l.mc_sigma_lo},
      {"mc_sigma_hi", &l.mc_sigma_hi},   {"mc_a_bar", &l.mc_a_bar},
      {"mc_a_bar_lo", &l.mc_a_bar_lo},   {"mc_a_bar_hi", &l.mc_a_bar_hi},
      {"mc_n0_per_s", &l.mc_n0_per_s},   {"mc_n0_lo", &l.mc_n0_lo},
      {"mc_n0_hi", &l.mc_n0_hi},         {"mc_limit_increment", &l.mc_limit_increment},
      {"mc_limit_lo", &l.mc_limit_lo},   {"mc_limit_hi", &l.mc_limit_hi},
      {"mc_design_level", &l.mc_design_level}, {"mc_design_lo", &l.mc_design_lo},
      {"mc_design_hi", &l.mc_design_hi}};
  for (const auto& [name, v] : mc) put(group, name, *v);
}

}  // namespace

void write_analysis_group(std::int64_t file_id, const AnalysisResults& r, const std::string& source) {
  h5::quiet();
  const hid_t file = static_cast<hid_t>(file_id);
  if (H5Lexists(file, "analysis", H5P_DEFAULT) > 0)
    h5::check(H5Ldelete(file, "analysis", H5P_DEFAULT), kField, "cannot replace /analysis");
  Handle top = h5::create_group(file, "analysis", kField);
  put(top.get(), "format", std::string(analysis_format_name));
  put(top.get(), "format_version", analysis_format_version);
  put(top.get(), "source", source);
  put(top.get(), "realizations", r.realizations);
  put(top.get(), "samples", r.samples);
  put(top.get(), "dx_ft", r.dx_ft);
  put(top.get(), "airspeed_fps", r.airspeed_fps);
  put(top.get(), "method", std::string(method_name(r.method)));
  put(top.get(), "flight_length_ft", r.flight_length_ft);
  put(top.get(), "crossings",
      std::string("up: x_k < y <= x_{k+1} at +level; down: x_k > -y >= x_{k+1} at -level; rates "
                  "per ft of path (per s = per ft x airspeed_fps, per hour = per s x 3600); level "
                  "in each channel's unit = level_sigma x sigma_generated"));
  Handle loads;
  if (r.loads_model) {
    loads = h5::create_group(top.get(), "loads", kField);
    for (const Attribute& a : r.loads_model->attributes())
      h5::write_attribute(loads.get(), a, false, 0, kField);
  }
  for (const ChannelResult& c : r.channels) {
    Handle g = h5::create_group(c.model.is_load ? loads.get() : top.get(), c.model.name, kField);
    write_channel(g.get(), c, r.airspeed_fps);
    for (const LoadComparison& l : r.loads)
      if (c.model.is_load && l.output == c.model.name) write_load_comparison(g.get(), l);
  }
}

struct LoadsHistoryWriter::Impl {
  Impl(hid_t file, const LoadsModel& m, std::int64_t rows, std::int64_t samples,
       std::int64_t chunk_rows)
      : samples_(samples), rows_(rows) {
    Handle g = h5::create_group(file, "loads", "output.path");
    for (const Attribute& a : m.attributes()) h5::write_attribute(g.get(), a, false, 0, "output.path");
    const hsize_t dims[2] = {hsize_t(rows), hsize_t(samples)};
    const hsize_t chunk[2] = {hsize_t(std::clamp<std::int64_t>(chunk_rows, 1, rows)), hsize_t(samples)};
    Handle space(H5Screate_simple(2, dims, nullptr), H5Sclose);
    Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    H5Pset_chunk(dcpl.get(), 2, chunk);
    for (int i = 0; i < m.system.n_outputs; ++i) {
      const std::string& name = m.system.output_names[std::size_t(i)];
      sets_.push_back(h5::checked(H5Dcreate2(g.get(), name.c_str(), H5T_IEEE_F32LE, space.get(),
                                             H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
                                  H5Dclose, "output.path", "cannot create /loads/" + name));
      h5::write_attribute(sets_.back().get(), {"units", m.system.output_units[std::size_t(i)]},
                          false, 0, "output.path");
      h5::write_attribute(sets_.back().get(), {"skip_samples", m.skip_samples}, false, 0,
                          "output.path");
    }
  }
  void write(std::int64_t row, std::int64_t count, const std::vector<float*>& outs, std::int64_t ld) {
    count = std::min(count, rows_ - row);
    if (count <= 0) return;
    rowbuf_.resize(std::size_t(count * samples_));
    for (std::size_t i = 0; i < sets_.size(); ++i) {
      // [sample][ld] -> [realization][sample], 16 realizations at a time (the writer's transpose)
      for (std::int64_t q0 = 0; q0 < count; q0 += 16) {
        const std::int64_t rows = std::min<std::int64_t>(16, count - q0);
        float* dst[16];
        for (std::int64_t j = 0; j < rows; ++j) dst[j] = rowbuf_.data() + (q0 + j) * samples_;
        copy_realizations_to_rows(outs[i], ld, samples_, q0, rows, dst);
      }
      Handle fs(H5Dget_space(sets_[i].get()), H5Sclose);
      const hsize_t start[2] = {hsize_t(row), 0}, cnt[2] = {hsize_t(count), hsize_t(samples_)};
      H5Sselect_hyperslab(fs.get(), H5S_SELECT_SET, start, nullptr, cnt, nullptr);
      Handle ms(H5Screate_simple(2, cnt, nullptr), H5Sclose);
      h5::check(H5Dwrite(sets_[i].get(), H5T_NATIVE_FLOAT, ms.get(), fs.get(), H5P_DEFAULT,
                         rowbuf_.data()),
                "output.path", "cannot write the loads histories");
    }
  }

  std::int64_t samples_, rows_;
  std::vector<Handle> sets_;
  std::vector<float> rowbuf_;
};

LoadsHistoryWriter::LoadsHistoryWriter(std::int64_t file_id, const LoadsModel& model,
                                       std::int64_t rows, std::int64_t samples,
                                       std::int64_t chunk_rows)
    : impl_(std::make_unique<Impl>(static_cast<hid_t>(file_id), model, rows, samples, chunk_rows)) {}

LoadsHistoryWriter::~LoadsHistoryWriter() = default;

void LoadsHistoryWriter::write(std::int64_t row, std::int64_t count,
                               const std::vector<float*>& outputs, std::int64_t ld) {
  impl_->write(row, count, outputs, ld);
}

namespace {

/// A byte copy of `from` into the open file `to_fd`: a reflink where the file system shares
/// extents, copy_file_range, else read / write.
void copy_contents(const std::string& from, int to_fd, const std::string& to, const std::string& field) {
  const int in = ::open(from.c_str(), O_RDONLY | O_CLOEXEC);
  if (in < 0) h5::fail(field, "cannot open '" + from + "'", errno);
  struct Close {
    int fd;
    ~Close() { ::close(fd); }
  } close_in{in};
  struct stat st {};
  if (::fstat(in, &st) != 0) h5::fail(field, "cannot stat '" + from + "'", errno);
  (void)::fchmod(to_fd, st.st_mode & 07777);
  if (::ioctl(to_fd, FICLONE, in) == 0) return;
  off_t left = st.st_size;
  bool by_range = true;
  while (left > 0) {
    ssize_t n = -1;
    if (by_range) {
      n = ::copy_file_range(in, nullptr, to_fd, nullptr, std::size_t(std::min<off_t>(left, off_t(1) << 30)), 0);
      if (n < 0 && (errno == EXDEV || errno == ENOSYS || errno == EOPNOTSUPP || errno == EINVAL) &&
          left == st.st_size) {
        by_range = false;
        continue;
      }
    } else {
      static thread_local std::vector<char> buf(std::size_t(1) << 20);
      n = ::read(in, buf.data(), buf.size());
      for (ssize_t done = 0; n > 0 && done < n;) {
        const ssize_t w = ::write(to_fd, buf.data() + done, std::size_t(n - done));
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) h5::fail(field, "cannot write '" + to + "'", w < 0 ? errno : EIO);
        done += w;
      }
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) h5::fail(field, "cannot copy '" + from + "' to '" + to + "'", errno);
    if (n == 0) h5::fail(field, "'" + from + "' changed size while it was copied");
    left -= n;
  }
}

}  // namespace

void check_analysis_target(const std::string& input, const AnalysisTarget& target) {
  const std::string& path = target.in_place ? input : target.output;
  const std::string field = target.in_place ? input : std::string("-o");
  if (!target.in_place) {
    struct stat a {}, b {};
    if (!path.empty() && ::stat(input.c_str(), &a) == 0 && ::stat(path.c_str(), &b) == 0 &&
        a.st_dev == b.st_dev && a.st_ino == b.st_ino)
      h5::fail(field, "'" + path + "' is the input file (use --in-place to replace its /analysis)");
  }
  io_detail::check_output_target(path, target.in_place || target.force, field);
}

void write_analysis_file(const std::string& input, const AnalysisTarget& target,
                         const AnalysisResults& results, const std::string& source,
                         const std::vector<Attribute>& root,
                         const std::vector<std::string>& remove_root) {
  h5::quiet();
  const std::string& path = target.in_place ? input : target.output;
  const std::string field = target.in_place ? input : std::string("-o");
  check_analysis_target(input, target);
  io_detail::TemporaryOutput out(path, target.in_place || target.force, field);
  const std::string& temp = out.temporary_path();
  {
    const int fd = ::open(temp.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
    if (fd < 0) h5::fail(field, "cannot open '" + temp + "'", errno);
    try {
      copy_contents(input, fd, temp, field);
    } catch (...) {
      ::close(fd);
      throw;
    }
    if (::close(fd) != 0) h5::fail(field, "cannot write '" + temp + "'", errno);
  }
  {
    Handle file = h5::checked(H5Fopen(temp.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose, field,
                              "cannot open the copy '" + temp + "' of '" + input + "'");
    write_analysis_group(file.get(), results, source);
    for (const std::string& name : remove_root) {
      const bool kept = std::any_of(root.begin(), root.end(), [&](const Attribute& a) { return a.name == name; });
      if (!kept && H5Aexists(file.get(), name.c_str()) > 0)
        h5::check(H5Adelete(file.get(), name.c_str()), field, "cannot remove attribute '" + name + "'");
    }
    for (const Attribute& a : root) h5::write_attribute(file.get(), a, false, 0, field);
    errno = 0;
    if (!file.close()) h5::fail(field, "closing '" + temp + "' failed (disk full?)", errno ? errno : EIO);
  }
  out.commit(true);
}

}  // namespace gustmc
