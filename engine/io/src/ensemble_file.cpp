// The gustmc-ensemble file outside the writer: its format check, attributes of an open file, and
// the block reader of `gustmc analyze`.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <cmath>
#include <string>

#include "ensemble_writer_impl.hpp"

namespace gustmc {

std::int64_t check_ensemble_file(const std::string& path) {
  quiet_hdf5();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw Error(Errc::io, path, "no such file" + (ec ? ": " + ec.message() : std::string()));
  if (std::filesystem::is_directory(path, ec)) throw Error(Errc::io, path, "is a directory");
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    const int fd = ::open(path.c_str(), O_RDONLY);
    if (fd < 0) throw Error(Errc::io, path, std::string("cannot open: ") + std::strerror(errno));
    ::close(fd);
    throw Error(Errc::hdf5, path, "not an HDF5 file");
  }
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.valid()) throw Error(Errc::hdf5, path, "cannot open the HDF5 file");
  auto bad = [&] { return Error(Errc::hdf5, path, "not a gustmc-ensemble file"); };
  if (H5Aexists(file.get(), "format") <= 0 || H5Aexists(file.get(), "format_version") <= 0)
    throw bad();
  Handle fa(H5Aopen(file.get(), "format", H5P_DEFAULT), H5Aclose);
  Handle t = h5::string_type();
  char* s = nullptr;
  if (H5Aread(fa.get(), t.get(), &s) < 0 || !s) throw bad();
  const std::string format = s;
  H5free_memory(s);
  if (format != ensemble_format_name) throw bad();
  Handle va(H5Aopen(file.get(), "format_version", H5P_DEFAULT), H5Aclose);
  Handle vt(H5Aget_type(va.get()), H5Tclose);
  Handle vs(H5Aget_space(va.get()), H5Sclose);
  // An integer scalar: a float 1.5 would read back converted to 1.
  if (H5Tget_class(vt.get()) != H5T_INTEGER || H5Sget_simple_extent_npoints(vs.get()) != 1)
    throw Error(Errc::hdf5, path, "attribute 'format_version' is not an integer");
  std::int64_t version = 0;
  if (H5Aread(va.get(), H5T_NATIVE_INT64, &version) < 0) throw bad();
  if (version > ensemble_format_version)
    throw Error(Errc::hdf5, path,
                "format_version " + std::to_string(version) + " is newer than this gustmc reads (" +
                    std::to_string(ensemble_format_version) + ")");
  if (version < 1)
    throw Error(Errc::hdf5, path,
                "format_version " + std::to_string(version) + " is not a valid version (1 to " +
                    std::to_string(ensemble_format_version) + ")");
  return version;
}


void write_file_attributes(std::int64_t file_id, const std::vector<Attribute>& attributes) {
  for (const Attribute& a : attributes) write_attribute(static_cast<hid_t>(file_id), a, false);
}

void write_dataset_attributes(std::int64_t file_id, Component c, const std::vector<Attribute>& attributes) {
  Handle ds = checked(H5Dopen2(static_cast<hid_t>(file_id), std::string(component_name(c)).c_str(), H5P_DEFAULT),
                      H5Dclose, "cannot open a component dataset");
  for (const Attribute& a : attributes) write_attribute(ds.get(), a, false);
}

struct EnsembleFileReader::Impl {
  std::string path;
  Handle file;
  std::vector<Attribute> root, generator;
  std::vector<Component> components;
  std::vector<Handle> sets;  // one per component
  std::vector<float> rows;   // [realization][sample] of one component of a block
};

namespace {

const Attribute* find(const std::vector<Attribute>& attributes, const std::string& name) {
  for (const Attribute& a : attributes)
    if (a.name == name) return &a;
  return nullptr;
}

/// The attributes of /generator, its vector datasets included (vectors longer than
/// kMaxVectorAttribute are 1-D datasets there).
std::vector<Attribute> read_generator_group(hid_t file) {
  std::vector<Attribute> gen;
  Handle g(H5Gopen2(file, "generator", H5P_DEFAULT), H5Gclose);
  if (!g.valid()) return gen;
  gen = h5::read_attributes(g.get());
  H5G_info_t info{};
  H5Gget_info(g.get(), &info);
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    char name[256];
    if (H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name, sizeof name,
                           H5P_DEFAULT) < 0)
      continue;
    Handle ds(H5Dopen2(g.get(), name, H5P_DEFAULT), H5Dclose);
    if (!ds.valid()) continue;
    Handle sp(H5Dget_space(ds.get()), H5Sclose);
    std::vector<double> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(sp.get())));
    if (H5Dread(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) >= 0)
      gen.push_back({name, std::move(v)});
  }
  return gen;
}

}  // namespace

EnsembleFileReader::EnsembleFileReader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  h5::quiet();
  Impl& m = *impl_;
  m.path = path;
  m.file = h5::checked(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, path, "cannot open");
  m.root = h5::read_attributes(m.file.get());
  m.generator = read_generator_group(m.file.get());
  if (const Attribute* a = find(m.root, "components"))
    if (const auto* s = std::get_if<std::string>(&a->value))
      for (std::size_t p = 0, q; p <= s->size(); p = q + 1) {
        q = s->find(',', p);
        if (q == std::string::npos) q = s->size();
        if (q <= p) continue;
        const Component c = parse_component(s->substr(p, q - p), "components");
        if (std::find(m.components.begin(), m.components.end(), c) != m.components.end())
          throw Error(Errc::hdf5, path,
                      "attribute 'components' = '" + *s + "' names '" +
                          std::string(component_name(c)) + "' twice");
        m.components.push_back(c);
      }
}

EnsembleFileReader::~EnsembleFileReader() = default;

const std::vector<Attribute>& EnsembleFileReader::root_attributes() const noexcept { return impl_->root; }
const std::vector<Attribute>& EnsembleFileReader::generator_attributes() const noexcept {
  return impl_->generator;
}

std::vector<Component> EnsembleFileReader::components() const {
  if (impl_->components.empty())
    throw Error(Errc::hdf5, impl_->path, "attribute 'components' missing or empty");
  return impl_->components;
}

namespace {
std::int64_t integer_attribute(const std::vector<Attribute>& root, const std::string& name,
                               const std::string& path) {
  const Attribute* a = find(root, name);
  const auto* v = a ? std::get_if<std::int64_t>(&a->value) : nullptr;
  if (!v) throw Error(Errc::hdf5, path, "attribute '" + name + "' missing");
  return *v;
}
}  // namespace

std::int64_t EnsembleFileReader::rows() const { return integer_attribute(impl_->root, "realizations", impl_->path); }
std::int64_t EnsembleFileReader::samples() const { return integer_attribute(impl_->root, "samples", impl_->path); }

void EnsembleFileReader::read_block(std::int64_t r0, const BatchView<float>& v) {
  Impl& m = *impl_;
  const std::int64_t nb = v.n_realizations, samples = v.n_samples;
  if (m.sets.empty()) {
    // Every dataset exactly realizations x samples: a smaller attribute would analyse part of
    // the data without a word, a larger one read past its end.
    const std::int64_t rows_attr = rows(), samples_attr = this->samples();
    for (Component c : m.components) {
      const std::string name(component_name(c));
      m.sets.push_back(h5::checked(H5Dopen2(m.file.get(), name.c_str(), H5P_DEFAULT), H5Dclose,
                                   m.path, "no dataset /" + name));
      Handle sp(H5Dget_space(m.sets.back().get()), H5Sclose);
      hsize_t dims[2] = {0, 0};
      if (H5Sget_simple_extent_ndims(sp.get()) != 2 ||
          H5Sget_simple_extent_dims(sp.get(), dims, nullptr) != 2 ||
          dims[0] != hsize_t(rows_attr) || dims[1] != hsize_t(samples_attr))
        throw Error(Errc::hdf5, m.path,
                    "dataset /" + name + " is " + std::to_string(dims[0]) + " x " +
                        std::to_string(dims[1]) + ", but the attributes realizations x samples say " +
                        std::to_string(rows_attr) + " x " + std::to_string(samples_attr));
    }
  }
  m.rows.resize(static_cast<std::size_t>(nb * samples));
  for (std::size_t i = 0; i < m.components.size(); ++i) {
    float* dst = v[m.components[i]];
    if (!dst) continue;
    Handle fs(H5Dget_space(m.sets[i].get()), H5Sclose);
    const hsize_t start[2] = {hsize_t(r0), 0}, count[2] = {hsize_t(nb), hsize_t(samples)};
    H5Sselect_hyperslab(fs.get(), H5S_SELECT_SET, start, nullptr, count, nullptr);
    Handle ms(H5Screate_simple(2, count, nullptr), H5Sclose);
    h5::check(H5Dread(m.sets[i].get(), H5T_NATIVE_FLOAT, ms.get(), fs.get(), H5P_DEFAULT, m.rows.data()),
              m.path, "cannot read /" + std::string(component_name(m.components[i])));
    // A NaN or infinite sample would make every statistic NaN: reported where it is.
    for (std::size_t k = 0; k < m.rows.size(); ++k)
      if (!std::isfinite(m.rows[k]))
        throw Error(Errc::hdf5, m.path,
                    "/" + std::string(component_name(m.components[i])) + " realization " +
                        std::to_string(r0 + std::int64_t(k) / samples) + " (row), sample " +
                        std::to_string(std::int64_t(k) % samples) + " is " +
                        (std::isnan(m.rows[k]) ? "NaN" : "infinite") +
                        ": the analysis needs finite samples");
    // [realization][sample] -> [sample][ld], in tiles of 16 x 16 for the caches.
    for (std::int64_t n0 = 0; n0 < samples; n0 += 16)
      for (std::int64_t q0 = 0; q0 < nb; q0 += 16)
        for (std::int64_t q = q0; q < std::min(nb, q0 + 16); ++q)
          for (std::int64_t n = n0; n < std::min(samples, n0 + 16); ++n)
            dst[n * v.ld + q] = m.rows[std::size_t(q * samples + n)];
  }
}

}  // namespace gustmc
