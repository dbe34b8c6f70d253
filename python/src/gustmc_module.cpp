// gustmc._gustmc: the nanobind bindings behind the gustmc Python package (python/gustmc/). The
// configuration goes through the TOML configuration layer of `gustmc run` (RunSettings,
// resolve_run_config), so keys, defaults, units and messages are the command line's; histories are
// written by the engine (generate_rows) into memory that NumPy then owns; long calls run with the
// GIL released on a worker thread while the calling thread watches for Ctrl-C.
#include <nanobind/nanobind.h>
// NumPy's C API for the arrays generate() returns: their base is the capsule that frees them.
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <time.h>
#include <vector>

#include "gustmc/analyze_job.hpp"
#include "gustmc/dryden_ensemble.hpp"
#include "gustmc/dryden_plan.hpp"
#include "gustmc/error.hpp"
#include "gustmc/generator_factory.hpp"
#include "gustmc/progress.hpp"
#include "gustmc/provenance.hpp"
#include "gustmc/row_generation.hpp"
#include "gustmc/run_config.hpp"
#include "gustmc/run_job.hpp"
#include "gustmc/sos_ensemble.hpp"
#include "gustmc/spectrum.hpp"
#include "gustmc/version.hpp"

namespace nb = nanobind;
using namespace nb::literals;

namespace gustmc::python {
namespace {

using Array2 = nb::ndarray<nb::numpy, float, nb::ndim<2>, nb::c_contig>;
using OutArray = nb::ndarray<float, nb::ndim<2>, nb::device::cpu>;

// ---- values between Python and the configuration layer ---------------------------------------

/// A Python value as the configuration value TOML would have given (bool before int: True is an
/// int in Python). Lists of strings or of numbers; anything else is an error naming the key.
ConfigValue to_config_value(const std::string& key, nb::handle v) {
  if (nb::isinstance<nb::bool_>(v)) return nb::cast<bool>(v);
  if (nb::isinstance<nb::int_>(v)) return nb::cast<std::int64_t>(v);
  if (nb::isinstance<nb::float_>(v)) return nb::cast<double>(v);
  if (nb::isinstance<nb::str>(v)) return nb::cast<std::string>(v);
  if (nb::isinstance<nb::list>(v) || nb::isinstance<nb::tuple>(v)) {
    std::vector<std::string> strings;
    std::vector<double> numbers;
    for (nb::handle item : v) {
      if (nb::isinstance<nb::str>(item))
        strings.push_back(nb::cast<std::string>(item));
      else if (!nb::isinstance<nb::bool_>(item) &&
               (nb::isinstance<nb::int_>(item) || nb::isinstance<nb::float_>(item)))
        numbers.push_back(nb::cast<double>(item));
      else
        throw Error(Errc::invalid_input, key, "list items must be strings or numbers");
    }
    if (!strings.empty() && !numbers.empty())
      throw Error(Errc::invalid_input, key, "a list of strings or of numbers, not both");
    if (!numbers.empty()) return numbers;
    return strings;
  }
  // NumPy scalars and other numbers: by their float() value.
  if (PyFloat_Check(v.ptr()) || PyNumber_Check(v.ptr())) {
    const double d = nb::cast<double>(nb::float_(v));
    return d;
  }
  throw Error(Errc::invalid_input, key,
              "expected a bool, int, float, str or list, got " +
                  std::string(nb::type_name(v.type()).c_str()));
}

using Items = std::vector<std::pair<std::string, nb::object>>;

/// The configuration of `gustmc run [FILE] --set ...`: the built-in job where no configuration is
/// given (`builtin`), else the keys' own defaults; then the TOML file, the TOML text and the keys
/// given one by one (later wins), each validated by name and type as it arrives.
RunSettings make_settings(const std::string& toml_file, const std::string& toml_text,
                          const std::string& source, const Items& items, bool builtin) {
  RunSettings s = builtin ? builtin_job_settings() : RunSettings{};
  if (!toml_file.empty()) s.merge_toml_file(toml_file);
  if (!toml_text.empty()) s.merge_toml(toml_text, source.empty() ? "<string>" : source);
  for (const auto& [key, value] : items) s.set(key, to_config_value(key, value));
  return s;
}

nb::object attribute_value(const decltype(Attribute::value)& v) {
  if (auto* d = std::get_if<double>(&v)) return nb::float_(*d);
  if (auto* i = std::get_if<std::int64_t>(&v)) return nb::int_(*i);
  if (auto* s = std::get_if<std::string>(&v)) return nb::str(s->c_str());
  const auto& x = std::get<std::vector<double>>(v);
  nb::list out;
  for (double d : x) out.append(d);
  return out;
}

nb::dict attribute_dict(const std::vector<Attribute>& attributes) {
  nb::dict d;
  for (const Attribute& a : attributes) d[a.name.c_str()] = attribute_value(a.value);
  return d;
}

/// A float64 NumPy array that owns a copy of `x`.
template <class T>
nb::object numpy_copy(const std::vector<T>& x) {
  T* p = new T[x.size() ? x.size() : 1];
  if (!x.empty()) std::memcpy(p, x.data(), x.size() * sizeof(T));
  nb::capsule owner(p, [](void* q) noexcept { delete[] static_cast<T*>(q); });
  return nb::cast(nb::ndarray<nb::numpy, T, nb::ndim<1>>(p, {x.size()}, owner));
}

/// A C-contiguous [rows][columns] float32 NumPy array over `p` (from std::aligned_alloc) whose base
/// is the capsule that frees it: NumPy owns the memory the engine wrote, nothing is copied.
nb::object numpy_owning(float* p, std::int64_t rows, std::int64_t columns) {
  nb::capsule owner(p, [](void* q) noexcept { std::free(q); });
  npy_intp dims[2] = {static_cast<npy_intp>(rows), static_cast<npy_intp>(columns)};
  PyObject* arr = PyArray_New(&PyArray_Type, 2, dims, NPY_FLOAT32, nullptr, p, 0,
                              NPY_ARRAY_CARRAY, nullptr);
  if (!arr) throw nb::python_error();
  if (PyArray_SetBaseObject(reinterpret_cast<PyArrayObject*>(arr), owner.release().ptr()) < 0) {
    Py_DECREF(arr);
    throw nb::python_error();
  }
  return nb::steal(arr);
}

/// CPU seconds of the whole process (every thread), as Python's time.process_time().
double process_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// ---- long calls: GIL released, Ctrl-C honoured ---------------------------------------------------

/// Runs f(cancel) on a worker thread with the GIL released; the calling thread wakes every 50 ms
/// and, holding the GIL for a moment, runs Python's signal handlers (PyErr_CheckSignals does so on
/// the main thread only). A handler that raises (KeyboardInterrupt) sets `cancel`, the worker's
/// engine stops at its next granule, and the Python exception propagates.
template <class F>
auto interruptible(F&& f) {
  using R = decltype(f(static_cast<const std::atomic<bool>*>(nullptr)));
  std::atomic<bool> cancel{false};
  std::optional<R> result;
  std::exception_ptr failure;
  bool done = false, raised = false;
  std::mutex m;
  std::condition_variable cv;
  {
    nb::gil_scoped_release release;
    std::thread worker([&] {
      try {
        result.emplace(f(&cancel));
      } catch (...) {
        failure = std::current_exception();
      }
      std::lock_guard lock(m);
      done = true;
      cv.notify_all();
    });
    std::unique_lock lock(m);
    while (!done) {
      cv.wait_for(lock, std::chrono::milliseconds(50));
      if (done || raised) continue;
      lock.unlock();
      {
        nb::gil_scoped_acquire acquire;
        if (PyErr_CheckSignals() != 0) {
          raised = true;
          cancel.store(true);
        }
      }
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  if (raised) throw nb::python_error();  // the handler's exception, still set on this thread
  if (failure) std::rethrow_exception(failure);
  return std::move(*result);
}

// ---- the plan ---------------------------------------------------------------------------------

struct PlanCore {
  RunConfig config;
  std::shared_ptr<const EnsembleGenerator> generator;

  PlanCore(const std::string& toml_file, const std::string& toml_text, const std::string& source,
           const Items& items, bool builtin)
      : config(resolve_run_config(make_settings(toml_file, toml_text, source, items, builtin))),
        generator(make_generator(config)) {}

  std::vector<std::string> component_names() const {
    std::vector<std::string> out;
    for (Component c : generator->components()) out.emplace_back(component_name(c));
    return out;
  }

  /// Realizations [first, first + count) into `out` (a sequence of arrays, one per component, or
  /// None: new arrays that NumPy owns). Returns the arrays in components() order.
  nb::list generate(std::uint64_t seed, std::uint64_t first, std::int64_t count, nb::object out,
                    int threads) const {
    const std::vector<Component> comps = generator->components();
    const std::int64_t samples = generator->samples();
    if (count < 1)
      throw Error(Errc::invalid_input, "realizations", "an empty range: count must be >= 1");
    RowDestinations dst;
    nb::list arrays;
    if (out.is_none()) {
      const std::size_t bytes = static_cast<std::size_t>(count) * static_cast<std::size_t>(samples) * 4;
      for (std::size_t k = 0; k < comps.size(); ++k) {
        auto* p = static_cast<float*>(std::aligned_alloc(64, (bytes + 63) / 64 * 64));
        if (!p) throw std::bad_alloc();
        arrays.append(numpy_owning(p, count, samples));
        dst.rows.push_back(p);
        dst.row_stride.push_back(samples);
      }
    } else {
      const std::size_t n = nb::len(out);
      if (n != comps.size())
        throw Error(Errc::invalid_input, "out",
                    "expected " + std::to_string(comps.size()) + " arrays (one per component), got " +
                        std::to_string(n));
      std::size_t k = 0;
      for (nb::handle h : out) {
        const std::string what = "out[" + std::to_string(k) + "] (" +
                                 std::string(component_name(comps[k])) + ")";
        OutArray a;
        if (!nb::try_cast<OutArray>(h, a, /*convert=*/false))
          throw Error(Errc::invalid_input, what, "expected a writable float32 NumPy array of shape (" +
                                                     std::to_string(count) + ", " + std::to_string(samples) + ")");
        if (a.shape(0) != static_cast<std::size_t>(count) || a.shape(1) != static_cast<std::size_t>(samples))
          throw Error(Errc::invalid_input, what,
                      "shape (" + std::to_string(a.shape(0)) + ", " + std::to_string(a.shape(1)) +
                          ") is not (" + std::to_string(count) + ", " + std::to_string(samples) + ")");
        if (a.stride(1) != 1 || a.stride(0) < samples)
          throw Error(Errc::invalid_input, what, "samples must be contiguous (stride 1) in each row");
        dst.rows.push_back(a.data());
        dst.row_stride.push_back(a.stride(0));
        arrays.append(h);
        ++k;
      }
    }
    std::shared_ptr<const EnsembleGenerator> g = generator;
    interruptible([&](const std::atomic<bool>* cancel) {
      generate_rows(*g, seed, first, count, dst, threads, cancel);
      return 0;
    });
    return arrays;
  }

  /// What the file of this plan's run holds as attributes, by HDF5 path ("/", "/generator", "/u").
  nb::dict attributes(std::uint64_t seed, std::uint64_t first, std::int64_t count) const {
    RunConfig c = config;
    c.seed = seed;
    c.first_realization = first;
    c.realizations = count;
    // As `gustmc run --set run.seed=S --realizations A:B` records them among the inputs.
    for (Attribute& a : c.inputs) {
      if (a.name == "run.seed") a.value = static_cast<std::int64_t>(seed);
      if (a.name == "run.first_realization") a.value = static_cast<std::int64_t>(first);
      if (a.name == "run.realizations") a.value = count;
    }
    nb::dict d;
    std::vector<Attribute> root = ensemble_provenance_attributes(c, *generator, count);
    for (const Attribute& a : ensemble_input_attributes(c)) root.push_back(a);
    d["/"] = attribute_dict(root);
    d["/generator"] = attribute_dict(generator->attributes());
    for (Component comp : generator->components()) {
      const std::string path = "/" + std::string(component_name(comp));
      double target = 0;
      {
        nb::gil_scoped_release release;
        target = target_sigma(c, comp);
      }
      d[path.c_str()] = attribute_dict({{"units", std::string(component_unit(comp))},
                                        {"sigma_target", target}});
    }
    return d;
  }

  /// The equal-power segmentation of each SoS component (Beal Eqs. 9-14).
  nb::dict segments() const {
    const auto* sos = dynamic_cast<const SosEnsemble*>(generator.get());
    if (!sos)
      throw Error(Errc::invalid_input, "generator.method",
                  std::string(method_name(generator->method())) +
                      " is not a sum of sinusoids: no segmentation (sos-* methods)");
    nb::dict d;
    for (const SosPlan& p : sos->plans()) {
      const Segmentation& s = p.segmentation();
      std::vector<double> lo, hi, cen, pw;
      for (const Segment& g : s.segments) {
        lo.push_back(g.omega_lo);
        hi.push_back(g.omega_hi);
        cen.push_back(g.omega_centroid);
        pw.push_back(g.power);
      }
      nb::dict e;
      e["omega_lo_rad_per_ft"] = numpy_copy(lo);
      e["omega_hi_rad_per_ft"] = numpy_copy(hi);
      e["omega_centroid_rad_per_ft"] = numpy_copy(cen);
      e["power"] = numpy_copy(pw);
      e["amplitude"] = s.amplitude;
      e["terms"] = s.terms();
      e["total_power"] = s.total_power;
      e["segmented_power"] = s.segmented_power;
      e["retained_power"] = s.retained_power;
      e["generated_variance"] = s.generated_variance();
      e["omega_end_rad_per_ft"] = s.omega_end;
      e["unit"] = std::string(component_unit(s.component));
      d[std::string(component_name(s.component)).c_str()] = e;
    }
    return d;
  }

  /// Wall and process CPU seconds (wall_0, cpu_0, wall_1, ...) of generate_rows into buffers
  /// allocated in C++ as generate() allocates them (fresh) or into the same buffers each time: the
  /// C++ side of bench/python_generate.py.
  std::vector<double> cpp_seconds(std::uint64_t seed, std::uint64_t first, std::int64_t count,
                                  int repeats, bool fresh) const {
    nb::gil_scoped_release release;
    const std::size_t n = generator->components().size();
    const std::int64_t samples = generator->samples();
    const std::size_t bytes = static_cast<std::size_t>(count) * static_cast<std::size_t>(samples) * 4;
    std::vector<double> out;
    auto allocate = [&] {
      auto* p = static_cast<float*>(std::aligned_alloc(64, (bytes + 63) / 64 * 64));
      if (!p) throw std::bad_alloc();
      return p;
    };
    // Reused buffers are allocated and touched before the clock starts, as an `out` array is.
    std::vector<float*> kept;
    if (!fresh)
      for (std::size_t k = 0; k < n; ++k) {
        kept.push_back(allocate());
        std::memset(kept.back(), 0, bytes);
      }
    for (int i = 0; i < repeats; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = process_cpu_s();
      if (fresh)
        for (std::size_t k = 0; k < n; ++k) kept.push_back(allocate());
      RowDestinations dst;
      for (float* p : kept) {
        dst.rows.push_back(p);
        dst.row_stride.push_back(samples);
      }
      generate_rows(*generator, seed, first, count, dst);
      out.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      out.push_back(process_cpu_s() - c0);
      if (fresh) {
        for (float* p : kept) std::free(p);
        kept.clear();
      }
    }
    for (float* p : kept) std::free(p);
    return out;
  }
};

// ---- the flight-loop stepper -----------------------------------------------------------------

struct StepperCore {
  std::unique_ptr<DrydenStepper> stepper;
  float* buffer = nullptr;
  nb::object array;  ///< [component][realization] view of `buffer`, made once

  StepperCore(const PlanCore& plan, std::uint64_t seed, std::uint64_t first, std::int64_t count) {
    const auto* dryden = dynamic_cast<const DrydenEnsemble*>(plan.generator.get());
    if (!dryden)
      throw Error(Errc::invalid_input, "generator.method",
                  std::string(method_name(plan.generator->method())) +
                      " cannot be stepped: the stepper needs a Dryden filter method "
                      "(dryden-beal | dryden-exact | vk-rational)");
    if (count < 1) throw Error(Errc::invalid_input, "realizations", "count must be >= 1");
    stepper = std::make_unique<DrydenStepper>(dryden->model(), seed, first, count);
    const std::size_t K = stepper->components().size();
    buffer = new float[K * static_cast<std::size_t>(count)]();
    nb::capsule owner(buffer, [](void* p) noexcept { delete[] static_cast<float*>(p); });
    array = nb::cast(Array2(buffer, {K, static_cast<std::size_t>(count)}, owner));
  }
  void step(double airspeed_fps, double dt_s) {
    if (!(airspeed_fps > 0) || !(dt_s > 0))
      throw Error(Errc::invalid_input, airspeed_fps > 0 ? "dt_s" : "airspeed_fps",
                  format_number(airspeed_fps > 0 ? dt_s : airspeed_fps) + " is outside (0, inf)");
    nb::gil_scoped_release release;
    stepper->step(airspeed_fps, dt_s, buffer);
  }
};

// ---- results as plain data --------------------------------------------------------------------

nb::dict channel_dict(const ChannelResult& c) {
  nb::dict d;
  d["name"] = c.model.name;
  d["unit"] = c.model.unit;
  d["is_load"] = c.model.is_load;
  d["sigma_spec"] = c.model.sigma_spec;
  d["sigma_expected"] = c.model.sigma_expected;
  d["spec_departure"] = c.model.spec_departure;
  d["sigma_hat"] = c.sigma_hat;
  d["sigma_ci_lo"] = c.sigma_ci_lo;
  d["sigma_ci_hi"] = c.sigma_ci_hi;
  d["mean_hat"] = c.mean_hat;
  d["skewness"] = c.skewness;
  d["kurtosis"] = c.kurtosis;
  d["n0_rice_per_ft"] = c.model.n0_rice_per_ft();
  d["sos_terms"] = c.model.sos_terms;
  d["realization_sigma"] = numpy_copy(c.realization_sigma);
  d["omega_rad_per_ft"] = numpy_copy(c.omega);
  d["psd_hat"] = numpy_copy(c.psd_hat);
  d["psd_target"] = numpy_copy(c.psd_target);
  d["psd_expected"] = numpy_copy(c.psd_expected);
  d["psd_dof"] = numpy_copy(c.psd_dof);
  d["psd_bins_inside_99"] = c.psd_bins_inside_99;
  d["lag_ft"] = numpy_copy(c.lag_ft);
  d["acov_hat"] = numpy_copy(c.acov_hat);
  d["acov_target"] = numpy_copy(c.acov_target);
  d["level"] = numpy_copy(c.levels);
  d["up"] = numpy_copy(c.up);
  d["down"] = numpy_copy(c.down);
  d["up_count_se"] = numpy_copy(c.up_count_se);
  d["down_count_se"] = numpy_copy(c.down_count_se);
  d["intervals"] = c.intervals;
  d["rate_up_per_ft"] = numpy_copy(c.rate_up_per_ft);
  d["rate_down_per_ft"] = numpy_copy(c.rate_down_per_ft);
  d["rate_ci_lo_per_ft"] = numpy_copy(c.rate_ci_lo_per_ft);
  d["rate_ci_hi_per_ft"] = numpy_copy(c.rate_ci_hi_per_ft);
  d["rate_rice_per_ft"] = numpy_copy(c.rate_rice_per_ft);
  d["rate_discrete_per_ft"] = numpy_copy(c.rate_discrete_per_ft);
  d["rate_sos_per_ft"] = numpy_copy(c.rate_sos_per_ft);
  d["sos_rate_error"] = numpy_copy(c.sos_rate_error);
  d["sos_derivative_ratio"] = c.sos_derivative_ratio;
  d["sos_amplitude"] = c.model.sos_amplitude;
  d["band_rad_per_ft"] = c.model.band_rad_per_ft;
  d["rho1"] = c.model.rho1;
  d["record_max"] = numpy_copy(c.record_max);
  d["record_min"] = numpy_copy(c.record_min);
  d["p_exceed_hat"] = numpy_copy(c.p_exceed_hat);
  d["p_exceed_pred"] = numpy_copy(c.p_exceed_pred);
  d["p_exceed_flight"] = numpy_copy(c.p_exceed_flight);
  nb::list w;
  for (const std::string& s : c.warnings) w.append(s);
  d["warnings"] = w;
  return d;
}

nb::dict load_dict(const LoadComparison& l) {
  nb::dict d;
  d["output"] = l.output;
  d["unit"] = l.unit;
#define GUSTMC_FIELD(f) d[#f] = l.f
  GUSTMC_FIELD(psd_sigma); GUSTMC_FIELD(psd_a_bar); GUSTMC_FIELD(psd_n0_per_s);
  GUSTMC_FIELD(psd_omega_max_rad_s); GUSTMC_FIELD(psd_n0_sampled_per_s);
  GUSTMC_FIELD(psd_limit_increment); GUSTMC_FIELD(psd_design_level);
  GUSTMC_FIELD(mc_sigma); GUSTMC_FIELD(mc_sigma_lo); GUSTMC_FIELD(mc_sigma_hi);
  GUSTMC_FIELD(mc_a_bar); GUSTMC_FIELD(mc_a_bar_lo); GUSTMC_FIELD(mc_a_bar_hi);
  GUSTMC_FIELD(mc_n0_per_s); GUSTMC_FIELD(mc_n0_lo); GUSTMC_FIELD(mc_n0_hi);
  GUSTMC_FIELD(mc_limit_increment); GUSTMC_FIELD(mc_limit_lo); GUSTMC_FIELD(mc_limit_hi);
  GUSTMC_FIELD(mc_design_level); GUSTMC_FIELD(mc_design_lo); GUSTMC_FIELD(mc_design_hi);
#undef GUSTMC_FIELD
  return d;
}

nb::dict results_dict(const AnalysisResults& r) {
  nb::dict d;
  d["realizations"] = r.realizations;
  d["samples"] = r.samples;
  d["dx_ft"] = r.dx_ft;
  d["airspeed_fps"] = r.airspeed_fps;
  d["flight_length_ft"] = r.flight_length_ft;
  d["method"] = std::string(method_name(r.method));
  nb::dict channels;
  for (const ChannelResult& c : r.channels) channels[c.model.name.c_str()] = channel_dict(c);
  d["channels"] = channels;
  nb::list loads;
  for (const LoadComparison& l : r.loads) loads.append(load_dict(l));
  d["loads"] = loads;
  d["table"] = format_analysis_table(r);
  return d;
}

nb::dict parameters_dict(const TurbulenceParameters& tp) {
  nb::dict d;
  d["model"] = std::string(model_name(tp.model));
  d["spec"] = std::string(spec_name(tp.spec));
  d["regime"] = std::string(regime_name(tp.regime));
  d["altitude_ft"] = tp.altitude_ft;
  d["airspeed_fps"] = tp.airspeed_fps;
  d["wingspan_ft"] = tp.wingspan_ft;
  d["sigma_u_fps"] = tp.sigma_u_fps;
  d["sigma_v_fps"] = tp.sigma_v_fps;
  d["sigma_w_fps"] = tp.sigma_w_fps;
  d["L_u_ft"] = tp.L_u_ft;
  d["L_v_ft"] = tp.L_v_ft;
  d["L_w_ft"] = tp.L_w_ft;
  d["vk_a_over_L"] = von_karman_a_over_L(tp.vk_constant);
  return d;
}

// ---- errors ---------------------------------------------------------------------------------

/// gustmc::Error as ValueError (bad input), OSError (files, HDF5) or RuntimeError (backend), with
/// the configuration key at fault as the exception's `key` attribute.
void translate_error(const std::exception_ptr& p, void*) {
  try {
    std::rethrow_exception(p);
  } catch (const Error& e) {
    PyObject* type = e.code() == Errc::invalid_input ? PyExc_ValueError
                     : e.code() == Errc::backend     ? PyExc_RuntimeError
                                                     : PyExc_OSError;
    PyObject* exc = PyObject_CallFunction(type, "s", e.what());
    if (!exc) return;
    PyObject* key = PyUnicode_FromString(e.field().c_str());
    if (key) {
      PyObject_SetAttrString(exc, "key", key);
      Py_DECREF(key);
    }
    PyErr_SetObject(type, exc);
    Py_DECREF(exc);
  }
}

}  // namespace
}  // namespace gustmc::python

NB_MODULE(_gustmc, m) {
  using namespace gustmc;
  using namespace gustmc::python;
  m.doc() = "gustmc's C++ engine (nanobind); use the gustmc package, not this module directly";
  if (_import_array() < 0) throw nb::python_error();
  nb::register_exception_translator(translate_error);
  m.attr("__version__") = version_string;
  m.attr("git_commit") = git_commit;

  m.def("config_keys", [] {
    nb::list out;
    for (const ConfigKey& k : run_config_keys()) {
      static const char* kinds[] = {"boolean", "integer", "number", "string", "string_list", "number_list"};
      out.append(nb::make_tuple(k.name, kinds[static_cast<int>(k.kind)], k.default_toml, k.help));
    }
    return out;
  }, "Every configuration key: (name, kind, default as TOML, help with unit and range).");
  m.def("default_config_toml", &default_run_config_toml,
        "The built-in default configuration as TOML (gustmc run --print-default).");
  m.def("nearest_config_key", [](const std::string& key) { return nearest_config_key(key); });
  m.def("resolve", [](const std::string& toml_file, const std::string& toml_text,
                      const std::string& source, const Items& items, bool builtin) {
    const RunConfig c = resolve_run_config(make_settings(toml_file, toml_text, source, items, builtin));
    nb::dict d;
    d["parameters"] = parameters_dict(c.parameters);
    d["inputs"] = attribute_dict(c.inputs);
    return d;
  }, "toml_file"_a, "toml_text"_a, "source"_a, "items"_a, "builtin"_a,
  "Validates a configuration; returns its spec point and every input (defaults filled in).");

  nb::class_<PlanCore>(m, "PlanCore")
      .def(nb::init<const std::string&, const std::string&, const std::string&, const Items&, bool>(),
           "toml_file"_a, "toml_text"_a, "source"_a, "items"_a, "builtin"_a)
      .def_prop_ro("components", &PlanCore::component_names)
      .def_prop_ro("samples", [](const PlanCore& p) { return p.generator->samples(); })
      .def_prop_ro("dx_ft", [](const PlanCore& p) { return p.generator->dx_ft(); })
      .def_prop_ro("method", [](const PlanCore& p) { return std::string(method_name(p.generator->method())); })
      .def_prop_ro("backend", [](const PlanCore& p) { return p.generator->backend(); })
      .def_prop_ro("seed", [](const PlanCore& p) { return p.config.seed; })
      .def_prop_ro("first_realization", [](const PlanCore& p) { return p.config.first_realization; })
      .def_prop_ro("realizations", [](const PlanCore& p) { return p.config.realizations; })
      .def_prop_ro("threads", [](const PlanCore& p) { return p.config.threads; })
      .def_prop_ro("parameters", [](const PlanCore& p) { return parameters_dict(p.config.parameters); })
      .def_prop_ro("inputs", [](const PlanCore& p) { return attribute_dict(p.config.inputs); })
      .def("warnings", [](const PlanCore& p) { return resolution_warnings(p.config); })
      .def("generate", &PlanCore::generate, "seed"_a, "first"_a, "count"_a, "out"_a.none(), "threads"_a)
      .def("attributes", &PlanCore::attributes, "seed"_a, "first"_a, "count"_a)
      .def("segments", &PlanCore::segments)
      .def("target_sigma", [](const PlanCore& p, const std::string& c) {
        return target_sigma(p.config, parse_component(c));
      })
      .def("cpp_seconds", &PlanCore::cpp_seconds, "seed"_a, "first"_a, "count"_a, "repeats"_a, "fresh"_a);

  nb::class_<StepperCore>(m, "StepperCore")
      .def(nb::init<const PlanCore&, std::uint64_t, std::uint64_t, std::int64_t>(), "plan"_a,
           "seed"_a, "first"_a, "count"_a)
      .def("step", &StepperCore::step, "airspeed_fps"_a, "dt_s"_a)
      .def_ro("array", &StepperCore::array)
      .def_prop_ro("position_ft", [](const StepperCore& s) { return s.stepper->position_ft(); })
      .def_prop_ro("components", [](const StepperCore& s) {
        std::vector<std::string> out;
        for (Component c : s.stepper->components()) out.emplace_back(component_name(c));
        return out;
      });

  m.def("run", [](const std::string& toml_file, const std::string& toml_text, const std::string& source,
                  const Items& items, bool builtin, bool force, bool progress) {
    RunConfig config = resolve_run_config(make_settings(toml_file, toml_text, source, items, builtin));
    config.output.force = force;
    std::vector<std::string> warnings = resolution_warnings(config);
    std::shared_ptr<const EnsembleGenerator> generator = make_generator(config);
    RunSummary s = interruptible([&](const std::atomic<bool>* cancel) {
      ProgressReporter reporter(config.realizations, stderr,
                                ProgressReporter::mode_for(stderr, !progress));
      RunSummary r = run_with_analysis(config, *generator, cancel,
                                       [&](std::int64_t done, std::int64_t) { reporter.update(done); });
      reporter.finish(r.write.stats.realizations);
      return r;
    });
    nb::dict d;
    d["path"] = s.write.path;
    d["realizations"] = s.write.stats.realizations;
    d["samples"] = generator->samples();
    d["file_bytes"] = s.write.file_bytes;
    d["wall_s"] = s.write.stats.wall_s;
    nb::dict sigma;
    for (std::size_t i = 0; i < s.write.stats.moments.size(); ++i) {
      const ComponentMoments& mo = s.write.stats.moments[i];
      nb::dict e;
      e["sigma_hat"] = mo.rms();
      e["mean_hat"] = mo.mean();
      e["sigma_target"] = i < s.write.sigma_target.size() ? s.write.sigma_target[i] : 0.0;
      sigma[std::string(component_name(mo.component)).c_str()] = e;
    }
    d["components"] = sigma;
    d["warnings"] = warnings;
    d["analysis"] = s.analysis ? nb::object(results_dict(*s.analysis)) : nb::none();
    return d;
  }, "toml_file"_a, "toml_text"_a, "source"_a, "items"_a, "builtin"_a, "force"_a, "progress"_a);

  m.def("analyze", [](const std::string& path, const std::vector<std::string>& overrides,
                      std::int64_t block_realizations, const std::string& output, bool in_place,
                      bool force) {
    AnalyzeOptions o;
    o.overrides = overrides;
    o.block_realizations = block_realizations;
    o.output = output;  // "" and !in_place: nothing is written, the input is never modified
    o.in_place = in_place;
    o.force = force;
    FileAnalysis fa = interruptible([&](const std::atomic<bool>*) { return analyze_ensemble(path, o); });
    nb::dict d = results_dict(fa.results);
    d["parameters"] = parameters_dict(fa.config.parameters);
    return d;
  }, "path"_a, "overrides"_a, "block_realizations"_a, "output"_a, "in_place"_a, "force"_a);

  m.def("spectrum", [](const std::string& component, const std::vector<double>& omega_rad_per_ft,
                       const Items& items) {
    const RunConfig c = resolve_run_config(make_settings("", "", "", items, true));
    const ComponentSpectrum s = ComponentSpectrum::make(parse_component(component), c.parameters);
    std::vector<double> phi(omega_rad_per_ft.size());
    for (std::size_t i = 0; i < phi.size(); ++i) {
      if (!(omega_rad_per_ft[i] >= 0))
        throw Error(Errc::invalid_input, "omega_rad_per_ft",
                    format_number(omega_rad_per_ft[i]) + " is outside [0, inf)");
      phi[i] = s.psd(omega_rad_per_ft[i]);
    }
    nb::dict d;
    d["phi"] = numpy_copy(phi);
    d["variance"] = s.variance();
    d["unit"] = std::string(component_unit(parse_component(component)));
    d["parameters"] = parameters_dict(c.parameters);
    return d;
  }, "component"_a, "omega_rad_per_ft"_a, "items"_a);
}
