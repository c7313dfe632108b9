#include "io/input_file.hpp"

#include <fmt/format.h>

#include "model/common/errors.hpp"

namespace railflex::io {
namespace fs = std::filesystem;

void check_input_file(const fs::path& path, const std::string& what, std::uintmax_t max_bytes) {
  std::error_code ec;
  const auto st = fs::status(path, ec);
  if (st.type() == fs::file_type::not_found || (ec && !fs::exists(fs::symlink_status(path, ec))))
    throw InputError(
        fmt::format("{}: cannot open: file not found (expected {})", path.string(), what));
  const char* kind = nullptr;
  switch (st.type()) {
    case fs::file_type::regular:
      break;
    case fs::file_type::directory:
      kind = "a directory";
      break;
    case fs::file_type::character:
    case fs::file_type::block:
      kind = "a device";
      break;
    case fs::file_type::fifo:
      kind = "a FIFO";
      break;
    case fs::file_type::socket:
      kind = "a socket";
      break;
    default:
      kind = ec ? "unreadable" : "not a regular file";
  }
  if (kind)
    throw InputError(
        fmt::format("{}: cannot open: it is {}, expected {}", path.string(), kind, what));
  const auto size = fs::file_size(path, ec);
  if (!ec && size > max_bytes)
    throw InputError(fmt::format("{}: {:.3g} MB is larger than the limit of {:.3g} MB for {}",
                                 path.string(), static_cast<double>(size) / 1048576.0,
                                 static_cast<double>(max_bytes) / 1048576.0, what));
}

}  // namespace railflex::io
