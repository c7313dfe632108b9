#pragma once
// A file a run case depends on (its own file, a preset, a data file) with its content hash, for
// the resolved case and summary.json (docs/run.md, "Resolved case").

#include <cstdint>
#include <filesystem>
#include <string>

namespace railflex::io {

struct InputFile {
  std::string role;            // e.g. "case", "vehicle preset", "wheel profile"
  std::filesystem::path path;  // absolute
  std::string sha256;          // io/sha256.hpp
};

}  // namespace railflex::io

namespace railflex::io {

// Size limits of the input files, in bytes (docs/bad-inputs.md): a case or a preset (TOML) 16 MB,
// a profile 64 MB, a modal JSON 512 MB, a measured or irregularity CSV 2 GB.
inline constexpr std::uintmax_t kMaxTomlBytes = 16u << 20;
inline constexpr std::uintmax_t kMaxProfileBytes = 64u << 20;
inline constexpr std::uintmax_t kMaxJsonBytes = 512u << 20;
inline constexpr std::uintmax_t kMaxCsvBytes = 2048ull << 20;

// Throws InputError unless `path` names a regular file (or a link to one) of at most max_bytes:
// "<path>: not found", "is a directory, expected <what>", "is a character device ...", "is
// larger than ...". `what` describes the expected file ("a TOML run case").
void check_input_file(const std::filesystem::path& path, const std::string& what,
                      std::uintmax_t max_bytes);

}  // namespace railflex::io
