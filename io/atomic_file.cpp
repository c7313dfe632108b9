#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iostream>
#include <vector>

#include "model/common/errors.hpp"

namespace railflex::io {
namespace fs = std::filesystem;

namespace {

const char* kind_of(fs::file_type t) {
  switch (t) {
    case fs::file_type::symlink:
      return "a symbolic link";
    case fs::file_type::directory:
      return "a directory";
    case fs::file_type::block:
      return "a block device";
    case fs::file_type::character:
      return "a character device";
    case fs::file_type::fifo:
      return "a FIFO";
    case fs::file_type::socket:
      return "a socket";
    case fs::file_type::regular:
      return "a regular file";
    default:
      return "not a regular file";
  }
}

mode_t current_umask() {
  const mode_t m = umask(0);
  umask(m);
  return m;
}

}  // namespace

void check_output_file(const fs::path& path, std::string_view what) {
  std::error_code ec;
  const auto st = fs::symlink_status(path, ec);
  if (ec || st.type() == fs::file_type::not_found || st.type() == fs::file_type::regular) return;
  throw InputError(fmt::format(
      "{} '{}' is {}: refusing to replace it with a regular file (give the path of a regular "
      "file or a new name{})",
      what, path.string(), kind_of(st.type()),
      st.type() == fs::file_type::symlink ? "; a link is never followed or replaced" : ""));
}

void check_output_dir(const fs::path& dir, std::string_view what) {
  std::error_code ec;
  const auto st = fs::status(dir, ec);
  if (!ec && st.type() != fs::file_type::not_found && st.type() != fs::file_type::directory)
    throw InputError(fmt::format("{} '{}' exists and is {}, not a directory", what, dir.string(),
                                 kind_of(st.type())));
}

void prepare_output_dir(const fs::path& dir, std::string_view what) {
  check_output_dir(dir, what);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    throw OutputError(
        fmt::format("cannot create the directory '{}' ({}): {}", dir.string(), what, ec.message()));
}

AtomicFile::AtomicFile(fs::path path, std::string_view what) : path_(std::move(path)), what_(what) {
  check_output_file(path_, what_);
  const fs::path dir = path_.has_parent_path() ? path_.parent_path() : fs::path(".");
  if (path_.has_parent_path()) prepare_output_dir(dir, fmt::format("the directory of {}", what_));
  std::string tmpl = (dir / ("." + path_.filename().string() + ".XXXXXX.tmp")).string();
  std::vector<char> name(tmpl.begin(), tmpl.end());
  name.push_back('\0');
  const int fd = mkstemps(name.data(), 4);  // O_CREAT | O_EXCL, mode 0600
  if (fd < 0)
    throw OutputError(fmt::format("cannot create a temporary file for {} '{}' in '{}': {}", what_,
                                  path_.string(), dir.string(), std::strerror(errno)));
  fchmod(fd, 0666 & ~current_umask());  // what an ordinary new file gets
  close(fd);
  temp_ = name.data();
  out_.open(temp_, std::ios::out | std::ios::trunc | std::ios::binary);
  if (!out_) {
    std::error_code ec;
    fs::remove(temp_, ec);
    throw OutputError(fmt::format("cannot open {} '{}' for writing", what_, path_.string()));
  }
  out_.precision(17);
}

AtomicFile::~AtomicFile() {
  if (done_) return;
  out_.close();
  std::error_code ec;
  fs::remove(temp_, ec);
}

void AtomicFile::commit() {
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  done_ = true;
  if (!ok || out_.fail()) {
    std::error_code ec;
    fs::remove(temp_, ec);
    throw OutputError(
        fmt::format("writing {} '{}' failed (disk full or I/O error)", what_, path_.string()));
  }
  try {
    rename_checked(temp_, path_);
  } catch (...) {
    std::error_code ec;
    fs::remove(temp_, ec);
    throw;
  }
}

fs::path AtomicFile::keep_partial() {
  out_.flush();
  out_.close();
  done_ = true;
  fs::path partial = path_.string() + ".partial";
  try {
    rename_checked(temp_, partial);
  } catch (const std::exception&) {
    return temp_;  // keep the data under its temporary name
  }
  return partial;
}

void rename_checked(const fs::path& from, const fs::path& to) {
  check_output_file(to, "output file");  // again: it may have appeared meanwhile
  std::error_code ec;
  fs::rename(from, to, ec);
  if (ec)
    throw OutputError(
        fmt::format("cannot rename '{}' to '{}': {}", from.string(), to.string(), ec.message()));
}

void write_file_atomically(const fs::path& path, const std::string& text, std::string_view what) {
  if (is_stdout(path.string())) {
    std::cout << text << std::flush;
    if (!std::cout) throw OutputError("writing to standard output failed");
    return;
  }
  AtomicFile file(path, what);
  file.stream() << text;
  file.commit();
}

}  // namespace railflex::io
