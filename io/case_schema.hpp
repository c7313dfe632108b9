#pragma once
// JSON Schema (draft-07) of the case format, generated from the key table (io/case_keys.hpp):
// every key with its type, SI unit ("x-unit"), default, valid range and description, unknown
// keys refused. Editors that read JSON Schema for TOML (Taplo, "Even Better TOML" in VS Code)
// complete and check case files with it; `railflex schema` prints it (docs/library.md).
//
// What the schema cannot say: conditions between keys (run.transient < run.t_end, keys read only
// for one irregularity type, ...), and which keys are required when presets may supply them
// (a key is required in the schema only where no table above it names a preset or data file).
// The case reader checks both (docs/run.md).

#include <string>
#include <string_view>
#include <vector>

namespace railflex::io {

// The schema of a file kind: "case" (a run case), "vehicle" (a vehicle file: [vehicle]),
// "irregularity" (an irregularity file: [irregularity.<name>]), "track" (a track file, the keys
// of [track]), "rail" (a rail section file, [track.rail]), "wheelset" (a wheelset FE file,
// [wheelset.fe]). Throws InputError for another kind.
std::string case_schema_json(std::string_view kind = "case");
const std::vector<std::string>& case_schema_kinds();

}  // namespace railflex::io
