// write_discrete_gust_file: the sweep as an HDF5 file, committed by rename.
#include "gustmc/discrete_gust_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <filesystem>

#include "gustmc/error.hpp"
#include "hdf5_support.hpp"
#include "output_target.hpp"

namespace gustmc {
namespace {

using h5::Handle;
const std::string kField = "discrete_gust.path";

void put(hid_t obj, const Attribute& a) { h5::write_attribute(obj, a, false, 0, kField); }

void write_sweep(hid_t top, const DiscreteGustSweep& w, GustDirection dir) {
  std::vector<const GustResponse*> rs;
  for (const GustResponse& r : w.responses)
    if (r.direction == dir) rs.push_back(&r);
  if (rs.empty()) return;
  Handle g = h5::create_group(top, std::string(name_of(gust_direction_names, dir)), kField);
  auto column = [&](auto field) {
    std::vector<double> v;
    for (const GustResponse* r : rs) v.push_back(field(*r));
    return v;
  };
  h5::write_vector(g.get(), "gradient_ft",
                   column([](const GustResponse& r) { return r.gradient_ft; }), kField);
  h5::write_vector(g.get(), "u_ds_tas_fps",
                   column([](const GustResponse& r) { return r.u_ds_tas_fps; }), kField);
  for (std::size_t i = 0; i < w.outputs.size(); ++i) {
    Handle o = h5::create_group(g.get(), w.outputs[i], kField);
    put(o.get(), {"unit", w.units[i]});
    h5::write_vector(o.get(), "peak_pos",
                     column([i](const GustResponse& r) { return r.peak_pos[i]; }), kField);
    h5::write_vector(o.get(), "peak_neg",
                     column([i](const GustResponse& r) { return r.peak_neg[i]; }), kField);
    h5::write_vector(o.get(), "t_peak_pos_s",
                     column([i](const GustResponse& r) { return r.t_peak_pos_s[i]; }), kField);
    h5::write_vector(o.get(), "t_peak_neg_s",
                     column([i](const GustResponse& r) { return r.t_peak_neg_s[i]; }), kField);
  }
}

void write_critical(hid_t top, const DiscreteGustSweep& w) {
  for (GustDirection dir : {GustDirection::vertical, GustDirection::lateral}) {
    Handle g;
    for (const CriticalGust& c : w.critical) {
      if (c.direction != dir) continue;
      if (!g.valid())
        g = h5::create_group(top, std::string(name_of(gust_direction_names, dir)), kField);
      Handle o = h5::create_group(g.get(), c.output, kField);
      put(o.get(), {"unit", c.unit});
      put(o.get(), {"gradient_ft", c.gradient_ft});
      put(o.get(), {"u_ds_tas_fps", c.u_ds_tas_fps});
      put(o.get(), {"increment", c.increment});
      put(o.get(), {"peak_pos", c.peak_pos});
      put(o.get(), {"peak_neg", c.peak_neg});
      put(o.get(), {"load_factor", std::int64_t{c.load_factor}});
      if (c.load_factor) {
        put(o.get(), {"design_pos", c.design_pos});
        put(o.get(), {"design_neg", c.design_neg});
      }
      h5::write_vector(o.get(), "t_s", c.history.t_s, kField);
      h5::write_vector(o.get(), "gust_fps", c.history.gust_fps, kField);
      for (std::size_t i = 0; i < w.outputs.size(); ++i)
        h5::write_vector(o.get(), w.outputs[i], c.history.outputs[i], kField);
    }
  }
}

void write_contents(hid_t file, const DiscreteGustSweep& w,
                    const std::vector<Attribute>& provenance) {
  put(file, {"format", std::string(discrete_gust_format_name)});
  put(file, {"format_version", discrete_gust_format_version});
  put(file, {"criteria",
             std::string("CS-25.341(a) (ED Decision 2012/008/R): U(s) = (U_ds/2)(1 - cos(pi s/H)), "
                         "U_ds = U_ref F_g (H/350 ft)^(1/6)")});
  for (const Attribute& a : provenance) put(file, a);
  std::string outs, units;
  for (std::size_t i = 0; i < w.outputs.size(); ++i) {
    outs += (i ? "," : "") + w.outputs[i];
    units += (i ? "," : "") + w.units[i];
  }
  for (const Attribute& a :
       std::vector<Attribute>{{"altitude_ft", w.condition.altitude_ft},
                              {"airspeed_fps", w.condition.airspeed_fps},
                              {"density_slug_ft3", w.density_slug_ft3},
                              {"u_ref_eas_fps", w.u_ref_eas_fps},
                              {"u_ref_tas_fps", w.u_ref_tas_fps},
                              {"f_g", w.f_g},
                              {"speed", std::string(name_of(gust_speed_names, w.speed))},
                              {"model", w.model_description},
                              {"outputs", outs},
                              {"units", units}})
    put(file, a);
  Handle sweep = h5::create_group(file, "sweep", kField);
  for (GustDirection dir : {GustDirection::vertical, GustDirection::lateral})
    write_sweep(sweep.get(), w, dir);
  Handle critical = h5::create_group(file, "critical", kField);
  write_critical(critical.get(), w);
}

}  // namespace

void write_discrete_gust_file(const std::string& path, const DiscreteGustSweep& sweep,
                              const std::vector<Attribute>& provenance, bool force) {
  h5::quiet();
  io_detail::TemporaryOutput out(path, force, kField);
  const std::string& temp = out.temporary_path();
  {
    Handle file = h5::checked(H5Fcreate(temp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT),
                              H5Fclose, kField, "cannot create '" + temp + "'");
    write_contents(file.get(), sweep, provenance);
    if (!file.close())
      h5::fail(kField, "closing '" + temp + "' failed (disk full?)", errno ? errno : EIO);
  }
  out.commit(true);
}

}  // namespace gustmc
