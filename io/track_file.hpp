#pragma once
// Track presets (cases/tracks/*.toml) -> model::TrackParams.
//
// The track file names its rail section file (rail.section, a path relative to
// the track file, e.g. "rails/chn60.toml"); any section key may be overridden in
// the track file's [rail] table (and so with --set rail.<key>=value). Every key
// is checked: a missing, mistyped, non-physical or unknown key throws InputError
// naming the file, line and key.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "model/track/track_params.hpp"

namespace railflex::io {

class CaseFile;
class CaseTable;

// Expands `rail.section` of the track tables at `table_key` of `file` ("" = the root of a track
// file, "track" in a run case): the section file (path relative to section_base) fills every key
// of the [rail] table that the table does not set, and the `section` key is removed, so the
// tables then hold the whole track (CaseFile::merge; the section file is recorded as an input).
void expand_rail_section(CaseFile& file, std::string_view table_key,
                         const std::filesystem::path& section_base);
// Reads the track tables below `root` (name, rail with its section keys, sleeper, pad, ballast,
// subgrade, ends), applying and recording the defaults; the caller checks for unknown keys.
model::TrackParams read_track_tables(const CaseTable& root, std::string_view default_name);

model::TrackParams read_track_file(const std::filesystem::path& path,
                                   const std::vector<std::string>& overrides = {});

// Same, from TOML text (name is used in messages; rail.section is resolved
// relative to base_dir).
model::TrackParams parse_track_text(const std::string& text, const std::filesystem::path& name,
                                    const std::filesystem::path& base_dir,
                                    const std::vector<std::string>& overrides = {});

}  // namespace railflex::io
