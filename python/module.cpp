// railflex._core: the Python module's C++ part (pybind11). The Python API is python/railflex/
// __init__.py (docs/library.md); this file only converts between the library and Python: cases,
// runs (the run driver of `railflex run`, run/run_driver.hpp), wheelset modes, contact sweeps
// and receptances (run/analyses.hpp), the case schema. Errors keep the CLI's messages.

#include <fmt/format.h>
#include <pybind11/complex.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <array>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "io/case_keys.hpp"
#include "io/case_schema.hpp"
#include "io/modal_file.hpp"
#include "io/run_case.hpp"
#include "model/common/errors.hpp"
#include "run/analyses.hpp"
#include "run/run_driver.hpp"
#include "run/system_factory.hpp"
#include "solvers/integrator_factory.hpp"

namespace py = pybind11;
namespace fs = std::filesystem;
using namespace railflex;

namespace {

py::ssize_t pyssize(std::size_t n) { return static_cast<py::ssize_t>(n); }

// A NumPy copy of a vector.
template <typename T>
py::array_t<T> to_array(const std::vector<T>& v) {
  return py::array_t<T>(pyssize(v.size()), v.data());
}

template <std::size_t N>
py::array_t<double> rows_of(const std::vector<std::array<double, N>>& v) {
  py::array_t<double> a({pyssize(v.size()), pyssize(N)});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < v.size(); ++i)
    for (std::size_t j = 0; j < N; ++j) m(i, j) = v[i][j];
  return a;
}

// A loaded case: its file, the overrides it was loaded with and the checked case.
struct Case {
  fs::path path;
  std::vector<std::string> overrides;
  std::shared_ptr<const io::RunCase> run_case;
};

Case load_case(const fs::path& path, const std::vector<std::string>& overrides) {
  Case c{path, overrides, nullptr};
  {
    py::gil_scoped_release release;
    c.run_case = std::make_shared<const io::RunCase>(io::load_run_case(path, overrides));
  }
  return c;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A directory for a run without an output directory (removed after the run).
fs::path temporary_run_dir() {
  std::string templ = (fs::temp_directory_path() / "railflex-run-XXXXXX").string();
  if (!mkdtemp(templ.data())) throw std::runtime_error("cannot create a temporary directory");
  return templ;
}

// Runs the case as `railflex run CASE --set ... [--t-end T] [--solver S] --out DIR` does and
// returns what the Python side assembles into a Result: channel names, units, the samples
// (t and the channels, one row per sample), the summary (or failure) JSON text, the report.
py::dict run_case(const Case& c, std::optional<double> t_end, std::optional<std::string> solver,
                  std::optional<fs::path> out, bool progress) {
  auto overrides = c.overrides;
  if (solver) overrides.push_back("solver.name=" + *solver);
  const bool temporary = !out;
  const fs::path dir = out ? *out : temporary_run_dir();

  std::vector<double> samples;
  run::RunReport report;
  std::optional<py::error_already_set> pending;  // the exception a Python signal handler raised
  {
    py::gil_scoped_release release;
    try {
      std::shared_ptr<const io::RunCase> rc = c.run_case;
      if (t_end || solver)
        rc = std::make_shared<const io::RunCase>(io::load_run_case(c.path, overrides, t_end));
      auto system = run::for_integrator(run::make_system(*rc), rc->solver.name);
      auto integrator =
          solvers::make_integrator(rc->solver.name, run::integrator_options(rc->solver, *system));
      auto d = run::driver_options(*rc, *system, dir);
      d.progress = progress ? &std::cerr : nullptr;
      d.on_sample = [&](double t, std::span<const double> ch) {
        samples.push_back(t);
        samples.insert(samples.end(), ch.begin(), ch.end());
      };
      // Ctrl-C: Python's handler only sets a flag while the GIL is released; run it (with the
      // GIL) at most every 50 ms and stop the run at the step it raised in.
      using Clock = std::chrono::steady_clock;
      auto last = Clock::now();
      d.stop_requested = [&]() -> int {
        if (pending) return SIGINT;
        const auto now = Clock::now();
        if (now - last < std::chrono::milliseconds(50)) return 0;
        last = now;
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() == 0) return 0;
        pending.emplace();
        return SIGINT;
      };
      report = run::run_simulation(*system, *integrator, d);
    } catch (...) {
      if (temporary) {
        std::error_code ec;
        fs::remove_all(dir, ec);
      }
      throw;
    }
  }
  const fs::path summary_file = dir / (report.ok ? "summary.json" : "failure.json");
  const std::string summary = read_text(summary_file);
  if (temporary) {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  if (pending) throw std::move(*pending);

  const std::size_t nc = report.channels.size();
  const std::size_t n = samples.size() / (nc + 1);
  // Column-major: each channel a contiguous column.
  py::array_t<double, py::array::f_style> data({pyssize(n), pyssize(nc + 1)});
  auto m = data.mutable_unchecked<2>();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j <= nc; ++j) m(i, j) = samples[i * (nc + 1) + j];

  py::dict r;
  r["channels"] = report.channels;
  r["units"] = report.units;
  r["data"] = data;
  r["summary"] = summary;
  r["ok"] = report.ok;
  r["out"] = temporary ? py::object(py::none()) : py::object(py::cast(dir));
  if (!report.ok)
    r["failure"] = fmt::format("solver failure at t = {:.9g} s ({}): {}", report.stats.t,
                               report.failure_flag, report.failure);
  return r;
}

struct Modes {
  run::WheelsetModesRun run;
};

py::dict modes_dict(const Modes& m) {
  const auto& d = m.run.modes.data;
  std::vector<double> f, zeta, mass, residual;
  std::vector<int> harmonic;
  std::vector<std::string> kind, plane;
  std::vector<std::array<double, 6>> rim_l, rim_r;
  std::vector<std::array<double, 3>> brg_l, brg_r;
  for (const auto& x : d.modes) {
    f.push_back(x.frequency_hz);
    zeta.push_back(x.damping_ratio);
    mass.push_back(x.modal_mass);
    residual.push_back(x.rim_fit_residual);
    harmonic.push_back(x.harmonic);
    kind.emplace_back(model::wheelset::to_string(x.kind));
    plane.emplace_back(model::wheelset::to_string(x.plane));
    rim_l.push_back(x.rim_left);
    rim_r.push_back(x.rim_right);
    brg_l.push_back(x.bearing_left);
    brg_r.push_back(x.bearing_right);
  }
  py::dict r;
  r["name"] = m.run.wheelset.name;
  r["frequency_hz"] = to_array(f);
  r["damping_ratio"] = to_array(zeta);
  r["modal_mass"] = to_array(mass);
  r["rim_fit_residual"] = to_array(residual);
  r["harmonic"] = to_array(harmonic);
  r["kind"] = kind;
  r["plane"] = plane;
  r["rim_left"] = rows_of(rim_l);
  r["rim_right"] = rows_of(rim_r);
  r["bearing_left"] = rows_of(brg_l);
  r["bearing_right"] = rows_of(brg_r);
  r["mass"] = d.mass;
  r["attachment_mass"] = d.attachment_mass;
  r["inertia"] = to_array(std::vector<double>(d.inertia.begin(), d.inertia.end()));
  r["centre_of_mass"] =
      to_array(std::vector<double>(d.centre_of_mass.begin(), d.centre_of_mass.end()));
  r["fmax_hz"] = m.run.wheelset.options.fmax_hz;
  r["solve_seconds"] = m.run.seconds;
  return r;
}

py::dict contact_dict(const run::ContactSweep& s) {
  py::array_t<double> table({pyssize(s.rows.size()), pyssize(s.columns.size())});
  auto m = table.mutable_unchecked<2>();
  for (std::size_t i = 0; i < s.rows.size(); ++i)
    for (std::size_t j = 0; j < s.columns.size(); ++j) m(i, j) = s.rows[i][j];
  py::dict r;
  r["wheel"] = s.wheel_name;
  r["rail"] = s.rail_name;
  r["geometry"] =
      py::dict(py::arg("gauge") = s.track.gauge, py::arg("inclination") = s.track.inclination,
               py::arg("flange_back") = s.track.flange_back,
               py::arg("tape_offset") = s.track.tape_offset, py::arg("r0") = s.track.r0);
  r["columns"] = s.columns;
  r["table"] = table;
  r["dr_min"] = s.dr_min;
  r["dr_max"] = s.dr_max;
  if (s.conicity)
    r["conicity"] =
        py::dict(py::arg("conicity") = s.conicity->conicity, py::arg("centre") = s.conicity->centre,
                 py::arg("y_left") = s.conicity->y_left, py::arg("y_right") = s.conicity->y_right);
  else
    r["conicity"] = py::none();
  r["conicity_error"] = s.conicity_error;
  r["flange_contact_y"] = s.flange_contact_y;
  r["rows_with_two_contacts"] = s.rows_with_two_contacts;
  r["jumps_left"] = s.jumps_left;
  r["jumps_right"] = s.jumps_right;
  return r;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "railflex: vehicle-track coupled dynamics with flexible wheelsets (C++ core)";
  m.attr("__version__") = RAILFLEX_VERSION;
  m.attr("source_dir") = RAILFLEX_SOURCE_DIR;

  // Error classes (the CLI's exit codes 2 and 1): railflex.InputError is a ValueError.
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<ModelError> model_error(m, "ModelError", PyExc_RuntimeError);
  static py::exception<solvers::IntegrationError> solver_error(m, "SolverError",
                                                               PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      input_error(e.what());
    } catch (const ModelError& e) {
      model_error(e.what());
    } catch (const solvers::IntegrationError& e) {
      solver_error(e.what());
    }
  });

  py::class_<Case>(m, "Case")
      .def_property_readonly("path", [](const Case& c) { return c.run_case->file; })
      .def_property_readonly("overrides", [](const Case& c) { return c.overrides; })
      .def("resolved", [](const Case& c) { return c.run_case->resolved_toml; })
      .def_property_readonly("t_end", [](const Case& c) { return c.run_case->run.t_end; })
      .def_property_readonly("transient", [](const Case& c) { return c.run_case->run.transient; })
      .def_property_readonly("sample_rate",
                             [](const Case& c) { return c.run_case->run.sample_rate; })
      .def_property_readonly("speed", [](const Case& c) { return c.run_case->system.speed; })
      .def_property_readonly("solver", [](const Case& c) { return c.run_case->solver.name; })
      .def_property_readonly("inputs", [](const Case& c) {
        py::list l;
        for (const auto& in : c.run_case->inputs)
          l.append(py::dict(py::arg("role") = in.role, py::arg("path") = in.path,
                            py::arg("sha256") = in.sha256));
        return l;
      });
  m.def("load_case", &load_case, py::arg("path"), py::arg("overrides"));
  m.def("run", &run_case, py::arg("case"), py::arg("t_end"), py::arg("solver"), py::arg("out"),
        py::arg("progress"));

  py::class_<Modes>(m, "Modes")
      .def("as_dict", &modes_dict)
      .def("modal_json", [](const Modes& x) { return io::modal_data_to_json(x.run.modes.data); })
      .def("write",
           [](const Modes& x, const fs::path& p) { io::write_modal_file(p, x.run.modes.data); });
  m.def(
      "modes",
      [](const fs::path& file, const std::vector<std::string>& overrides, double fmax,
         const std::vector<int>& harmonics, const std::string& source) {
        Modes r;
        {
          py::gil_scoped_release release;
          r.run = run::wheelset_modes(file, overrides, fmax, harmonics);
        }
        r.run.modes.data.source = source;
        return r;
      },
      py::arg("file"), py::arg("overrides"), py::arg("fmax"), py::arg("harmonics"),
      py::arg("source"));

  m.def(
      "contact",
      [](const std::string& wheel, const std::string& rail, const std::string& preset,
         std::optional<double> gauge, std::optional<double> inclination,
         std::optional<double> flange_back, std::optional<double> tape_offset,
         std::optional<double> r0, std::optional<double> rail_file_inclination, double gap_tol,
         double y_from, double y_to, double y_step, double yaw_per_y, double amplitude) {
        run::ContactSweepSpec s;
        if (!preset.empty())
          s.geometry.preset =
              run::geometry_preset_path(preset, fs::path(RAILFLEX_SOURCE_DIR) / "cases");
        s.geometry.gauge = gauge;
        s.geometry.inclination = inclination;
        s.geometry.flange_back = flange_back;
        s.geometry.tape_offset = tape_offset;
        s.geometry.r0 = r0;
        s.geometry.gap_tolerance = gap_tol;
        s.wheel = wheel;
        s.rail = rail;
        s.rail_file_inclination = rail_file_inclination;
        s.y_from = y_from;
        s.y_to = y_to;
        s.y_step = y_step;
        s.yaw_per_y = yaw_per_y;
        s.amplitude = amplitude;
        run::ContactSweep sweep;
        {
          py::gil_scoped_release release;
          sweep = run::contact_sweep(s);
        }
        return contact_dict(sweep);
      },
      py::arg("wheel"), py::arg("rail"), py::arg("preset"), py::arg("gauge"),
      py::arg("inclination"), py::arg("flange_back"), py::arg("tape_offset"), py::arg("r0"),
      py::arg("rail_file_inclination"), py::arg("gap_tol"), py::arg("y_from"), py::arg("y_to"),
      py::arg("y_step"), py::arg("yaw_per_y"), py::arg("amplitude"));

  m.def(
      "receptance",
      [](const fs::path& track, const std::vector<std::string>& overrides, const std::string& at,
         const std::string& dir, const std::string& rail, double f_from, double f_to,
         double f_step) {
        run::Receptance r;
        {
          py::gil_scoped_release release;
          r = run::track_receptance({track, overrides, at, dir, rail, f_from, f_to, f_step});
        }
        py::dict d;
        d["track"] = r.params.name;
        d["x"] = r.x;
        d["dofs"] = r.dofs;
        d["f"] = to_array(r.f);
        d["alpha"] = to_array(r.alpha);
        return d;
      },
      py::arg("track"), py::arg("overrides"), py::arg("at"), py::arg("dir"), py::arg("rail"),
      py::arg("f_from"), py::arg("f_to"), py::arg("f_step"));

  m.def("schema", &io::case_schema_json, py::arg("kind") = "case");
  m.def("case_keys_markdown", &io::case_keys_markdown);
}
