#pragma once
// Output files that are either complete or absent. Data go to a temporary file with a unique
// name in the target's directory (".<name>.XXXXXX.tmp", created exclusively), which commit()
// renames onto the target. A file never committed is removed; keep_partial() renames it to
// "<path>.partial" instead. An existing target must be a regular file: a symbolic link, a
// directory, a device, a FIFO or a socket is refused (InputError, exit code 2) and never
// replaced. A write that fails (disk full, I/O error) throws OutputError (exit code 5).
// docs/exit-codes.md.

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace railflex::io {

// The output could not be written (disk full, permissions, I/O error): exit code 4.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws InputError unless `path` is absent or a regular file (not a link to one). `what`
// names it in the message (e.g. "--out").
void check_output_file(const std::filesystem::path& path, std::string_view what);
// Throws InputError unless `dir` is absent or a directory (a link to a directory is accepted:
// the user named it).
void check_output_dir(const std::filesystem::path& dir, std::string_view what);
// check_output_dir, then creates it (and its parents).
void prepare_output_dir(const std::filesystem::path& dir, std::string_view what);
// "-": the option means standard output.
inline bool is_stdout(std::string_view path) { return path == "-"; }

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path path, std::string_view what = "output file");
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return out_; }
  // Flushes, closes and renames the temporary file onto the final path.
  void commit();
  // Renames the temporary file to "<path>.partial" (for example the time histories up to a
  // solver failure) and returns that path.
  std::filesystem::path keep_partial();

  const std::filesystem::path& path() const { return path_; }
  const std::filesystem::path& temporary_path() const { return temp_; }

 private:
  std::filesystem::path path_;
  std::filesystem::path temp_;
  std::string what_;
  std::ofstream out_;
  bool done_ = false;
};

// Writes text to path atomically; "-" writes it to standard output.
void write_file_atomically(const std::filesystem::path& path, const std::string& text,
                           std::string_view what = "output file");

// Renames from onto to, refusing a `to` that is not absent or a regular file; a failure is an
// OutputError naming both paths.
void rename_checked(const std::filesystem::path& from, const std::filesystem::path& to);

}  // namespace railflex::io
