#pragma once
// Vehicle presets: the [vehicle] table of a TOML case or part file (cases/vehicles/*.toml).
// Keys are dotted and overridable: `--set vehicle.primary.kz=1.2e6`. docs/vehicle.md lists them.

#include <filesystem>
#include <string>
#include <vector>

#include "model/vehicle/vehicle_params.hpp"

namespace railflex::io {

class CaseTable;
class CaseFile;

// Reads a [vehicle] table; every value is checked (name of the key and its line on error).
model::VehicleParams read_vehicle(const CaseTable& vehicle);

// Loads a vehicle file (whose root holds [vehicle]), applies overrides, rejects unknown keys.
model::VehicleParams load_vehicle_file(const std::filesystem::path& path,
                                       const std::vector<std::string>& overrides = {});

// Reads the [vehicle] table of a case. With `preset = "path"` in it (relative to base_dir), every
// key of the preset's [vehicle] table that the case does not set is first moved into the case
// (CaseFile::merge, keeping the preset's file and line for messages) and `vehicle.preset` is
// removed, so the case's own keys and `--set vehicle.<key>=...` override the preset, the
// unknown-key check of the case covers the vehicle, and the resolved case holds the complete
// vehicle (the preset's path and sha256 as a comment; CaseFile::inputs() lists it).
model::VehicleParams read_case_vehicle(CaseFile& case_file, const std::filesystem::path& base_dir);

}  // namespace railflex::io
