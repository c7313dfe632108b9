// `railflex modes`: free–free modes of a flexible wheelset from its parametrised
// meridional section (docs/flexible-wheelset.md), written as a modal JSON file.

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "io/atomic_file.hpp"
#include "io/modal_file.hpp"
#include "io/wheelset_file.hpp"
#include "model/common/errors.hpp"
#include "run/analyses.hpp"

namespace {

namespace mw = railflex::model::wheelset;

struct ModesOptions {
  std::string wheelset;
  double fmax = 0;  // 0: from the file (default 600 Hz)
  std::vector<int> harmonics;
  std::string out = "modes.json";
  std::string shapes;
  std::vector<std::string> set;
};

// Mesh and nodal amplitudes for scripts/plot_modes.py.
void write_shapes(const std::string& path, const mw::WheelsetModes& r) {
  nlohmann::json j;
  j["format"] = "railflex-wheelset-shapes";
  j["note"] = "meridional mesh (r, a) in m; per mode the amplitudes [U_r, U_a, U_theta] per node";
  nlohmann::json nodes = nlohmann::json::array(), elems = nlohmann::json::array(),
                 regions = nlohmann::json::array();
  for (const auto& n : r.mesh.mesh.nodes) nodes.push_back({n.r, n.a});
  for (std::size_t e = 0; e < r.mesh.mesh.elements.size(); ++e) {
    elems.push_back(r.mesh.mesh.elements[e]);
    regions.push_back(static_cast<int>(r.mesh.mesh.element_region[e]));
  }
  j["nodes"] = nodes;
  j["elements"] = elems;
  j["element_region"] = regions;
  nlohmann::json modes = nlohmann::json::array();
  for (std::size_t i = 0; i < r.data.modes.size(); ++i) {
    const auto& m = r.data.modes[i];
    if (r.families[i] == mw::Family::sine) continue;  // same meridional shape as its cosine twin
    modes.push_back({{"frequency_hz", m.frequency_hz},
                     {"harmonic", m.harmonic},
                     {"kind", std::string(mw::to_string(m.kind))},
                     {"amplitudes", r.shapes[i]}});
  }
  j["modes"] = modes;
  railflex::io::write_file_atomically(path, j.dump() + "\n", "--shapes");
}

int run_modes(const ModesOptions& o) {
  if (railflex::io::is_stdout(o.out) && railflex::io::is_stdout(o.shapes))
    throw railflex::InputError("--out - and --shapes -: only one of them can be standard output");
  railflex::io::check_output_file(o.out, "--out");
  if (!o.shapes.empty()) railflex::io::check_output_file(o.shapes, "--shapes");
  const auto run =
      railflex::run::wheelset_modes(o.wheelset, o.set, o.fmax, o.harmonics, &std::cerr);
  const auto& c = run.wheelset;
  const mw::WheelsetModes& r = run.modes;
  const double secs = run.seconds;
  auto data = r.data;
  data.source = fmt::format("railflex modes --wheelset {} (axisymmetric-harmonic FE)", o.wheelset);

  // The table goes to stderr when a JSON output owns stdout.
  std::FILE* say =
      railflex::io::is_stdout(o.out) || railflex::io::is_stdout(o.shapes) ? stderr : stdout;
  fmt::print(
      say,
      "wheelset '{}': mass {:.1f} kg ({:.1f} kg of it attachments), inertia [{:.1f}, {:.1f}, "
      "{:.1f}] kg·m² about the centre, centre of mass at y = {:.4f} m\n",
      c.name, data.mass, data.attachment_mass, data.inertia[0], data.inertia[1], data.inertia[2],
      data.centre_of_mass[1]);
  fmt::print(say, "mesh: {} nodes, {} elements (9-node); equations per harmonic:",
             r.mesh.mesh.node_count(), r.mesh.mesh.element_count());
  for (std::size_t i = 0; i < r.dofs_per_harmonic.size(); ++i)
    fmt::print(say, " n={}: {}", c.options.harmonics[i], r.dofs_per_harmonic[i]);
  fmt::print(say, "; solved in {:.2f} s\n", secs);
  fmt::print(
      say,
      "rim: rigid motion of the rim section at the contact [u_x u_y u_z (m) θ_x θ_y θ_z (rad)]; "
      "bearing: axle-box centre [u_x u_y u_z (m)]; per unit modal coordinate (modal mass 1 kg)\n");
  fmt::print(
      say,
      "{:>3} {:>9} {:>2} {:<8} {:<10} {:>4} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10}  {:>10} "
      "{:>10} {:>10} {:>8}\n",
      "#", "f (Hz)", "n", "kind", "plane", "side", "rim u_x", "u_y", "u_z", "θ_x", "θ_y", "θ_z",
      "brg u_x", "u_y", "u_z", "fit res");
  for (std::size_t i = 0; i < data.modes.size(); ++i) {
    const auto& m = data.modes[i];
    for (int s = 0; s < 2; ++s) {
      const auto& rim = s == 0 ? m.rim_left : m.rim_right;
      const auto& b = s == 0 ? m.bearing_left : m.bearing_right;
      if (s == 0)
        fmt::print(say, "{:>3} {:>9.2f} {:>2} {:<8} {:<10} {:>4}", i + 1, m.frequency_hz,
                   m.harmonic, mw::to_string(m.kind), mw::to_string(m.plane), "L");
      else
        fmt::print(say, "{:>3} {:>9} {:>2} {:<8} {:<10} {:>4}", "", "", "", "", "", "R");
      for (double v : rim) fmt::print(say, " {:>10.3e}", v);
      fmt::print(say, " ");
      for (double v : b) fmt::print(say, " {:>10.3e}", v);
      if (s == 0) fmt::print(say, " {:>8.3f}", m.rim_fit_residual);
      fmt::print(say, "\n");
    }
  }
  if (railflex::io::is_stdout(o.out))
    railflex::io::write_file_atomically("-", railflex::io::modal_data_to_json(data));
  else
    railflex::io::write_modal_file(o.out, data);
  fmt::print(say, "wrote {} ({} modes up to {} Hz)\n", o.out, data.modes.size(), c.options.fmax_hz);
  if (!o.shapes.empty()) {
    write_shapes(o.shapes, r);
    fmt::print(say, "wrote {} (mesh and mode shapes for scripts/plot_modes.py)\n", o.shapes);
  }
  return 0;
}

const bool registered = railflex::cli::register_command(
    "modes", "Free–free modes and interface shapes of a flexible wheelset (modal JSON)",
    [](CLI::App& app) -> railflex::cli::Runner {
      auto o = std::make_shared<ModesOptions>();
      app.add_option("--wheelset", o->wheelset,
                     "wheelset geometry file, e.g. cases/wheelsets/crh380a.toml")
          ->required();
      app.add_option("--fmax", o->fmax,
                     "highest frequency kept, Hz (default: modes.fmax_hz of the file, 600)");
      app.add_option("--harmonics", o->harmonics, "Fourier harmonics about the axle, e.g. 0,1")
          ->delimiter(',');
      app.add_option("--out", o->out, "modal JSON output file (- : standard output)")
          ->capture_default_str();
      app.add_option("--shapes", o->shapes,
                     "also write the mesh and mode shapes (JSON) for plotting");
      app.add_option("--set", o->set, "override a file value, key=value (repeatable)");
      return [o] { return run_modes(*o); };
    });

}  // namespace
