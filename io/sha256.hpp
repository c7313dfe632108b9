#pragma once
// SHA-256 (FIPS 180-4) of bytes and of files: the content hashes that tie a resolved run case to
// the data files it names (docs/run.md, "Resolved case").

#include <filesystem>
#include <string>
#include <string_view>

namespace railflex::io {

// Lower-case hex digest (64 characters).
std::string sha256_hex(std::string_view bytes);
// Digest of a file's bytes; InputError if it cannot be read.
std::string sha256_file(const std::filesystem::path& path);

}  // namespace railflex::io
