#pragma once
// A file a run case depends on (its own file, a preset, a data file) with its content hash, for
// the resolved case and summary.json (docs/run.md, "Resolved case").

#include <filesystem>
#include <string>

namespace railflex::io {

struct InputFile {
  std::string role;            // e.g. "case", "vehicle preset", "wheel profile"
  std::filesystem::path path;  // absolute
  std::string sha256;          // io/sha256.hpp
};

}  // namespace railflex::io
