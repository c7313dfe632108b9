#pragma once
// Options shared by `railflex contact` and `railflex conicity`: profiles and
// track/wheelset geometry (defaults: the European preset, cases/geometry/european.toml).

#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <string>

#include "io/profile_files.hpp"
#include "model/common/errors.hpp"
#include "model/contact/geometry_track.hpp"
#include "run/analyses.hpp"

namespace railflex::cli {

struct GeometryOptions {
  std::string wheel = "S1002";
  std::string rail = "60E1";
  std::optional<double> rail_file_inclination;
  std::string preset;
  model::TrackGeometry track;  // defaults = European
  CLI::Option *gauge = nullptr, *inclination = nullptr, *flange_back = nullptr,
              *tape_offset = nullptr, *r0 = nullptr;
  double gap_tol = 1e-5;

  void add(CLI::App& app) {
    app.add_option("--wheel", wheel,
                   "S1002, cone-1:40, cone-1:20, cone:<slope> or a .prw / y z [mm] file")
        ->capture_default_str();
    app.add_option("--rail", rail, "60E1 (UIC60), 60E2, or a .prr / y z [mm] file")
        ->capture_default_str();
    app.add_option("--rail-file-inclination", rail_file_inclination,
                   "for a rail file: the inclination already in it (0 upright, 0.025 = 1:40)");
    app.add_option("--preset", preset,
                   "track/wheelset preset: european, crh, or a TOML file (cases/geometry/)");
    inclination = app.add_option("--inclination", track.inclination, "rail inclination (slope)")
                      ->capture_default_str();
    gauge = app.add_option("--gauge", track.gauge, "gauge 14 mm below the rail top [m]")
                ->capture_default_str();
    flange_back = app.add_option("--flange-back", track.flange_back, "back-to-back distance [m]")
                      ->capture_default_str();
    tape_offset =
        app.add_option("--tape-offset", track.tape_offset, "tape circle from the wheel back [m]")
            ->capture_default_str();
    r0 = app.add_option("--r0", track.r0, "nominal rolling radius [m]")->capture_default_str();
    app.add_option("--gap-tol", gap_tol,
                   "contacts within this gap of the touching one are counted [m]")
        ->capture_default_str();
  }

  // The geometry from the preset (if any) with explicit options on top.
  run::GeometrySpec spec() const {
    run::GeometrySpec s;
    if (!preset.empty())
      s.preset =
          run::geometry_preset_path(preset, std::filesystem::path(RAILFLEX_SOURCE_DIR) / "cases");
    if (gauge->count()) s.gauge = track.gauge;
    if (inclination->count()) s.inclination = track.inclination;
    if (flange_back->count()) s.flange_back = track.flange_back;
    if (tape_offset->count()) s.tape_offset = track.tape_offset;
    if (r0->count()) s.r0 = track.r0;
    s.gap_tolerance = gap_tol;
    return s;
  }
  model::TrackGeometry resolve() const { return run::resolve_geometry(spec()); }
};

}  // namespace railflex::cli
