#pragma once
// Wheelset geometry files (cases/wheelsets/*.toml): the meridional section, the
// steel, the mesh and the modal options. Key reference: docs/flexible-wheelset.md.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "model/wheelset/modes.hpp"

namespace railflex::io {

class CaseTable;

struct WheelsetCase {
  std::string name;
  std::filesystem::path path;
  model::wheelset::WheelsetGeometry geometry;
  model::wheelset::Material material;
  model::wheelset::ModeOptions options;  // mesh, damping, fmax and harmonics from the file
};

// Reads and validates a wheelset file; `overrides` are "key=value" (as --set).
// Throws InputError naming the file, line and key for a missing, mistyped, unknown or
// inconsistent value.
WheelsetCase load_wheelset_case(const std::filesystem::path& path,
                                const std::vector<std::string>& overrides = {});
// Reads the wheelset tables below `root` (a wheelset file's root, or [wheelset.fe] of a run case),
// applying and recording defaults; the caller checks for unknown keys. `path` is root's file.
WheelsetCase read_wheelset_tables(const CaseTable& root, std::string_view default_name);
WheelsetCase parse_wheelset_case(std::string_view text, const std::filesystem::path& name);

}  // namespace railflex::io
