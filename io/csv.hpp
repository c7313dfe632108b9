#pragma once
// CSV output with a header row, the stream's precision (general format, as std::ostream
// writes a double), and NaN written as an empty field ("no value", e.g. no second contact
// point). Rows are formatted by std::to_chars into one buffer: std::to_chars(general, p) is
// specified as printf's %.{p}g, which is what the stream writes, and is several times faster
// (a run's time series is millions of numbers).

#include <charconv>
#include <cmath>
#include <ostream>
#include <span>
#include <string>
#include <vector>

namespace railflex::io {

inline void write_csv_header(std::ostream& out, const std::vector<std::string>& columns) {
  for (std::size_t i = 0; i < columns.size(); ++i) out << (i ? "," : "") << columns[i];
  out << '\n';
}

// Formats one row (values, ',' between them, '\n') into buf from offset `at`, growing it; returns
// the new end offset.
inline std::size_t format_csv_row(std::vector<char>& buf, std::size_t at,
                                  std::span<const double> values, int precision) {
  // At most 1 + 17 digits + '.' + "e-308" per number, and the separators.
  if (buf.size() < at + values.size() * 32 + 1) buf.resize(at + values.size() * 32 + 1);
  char* p = buf.data() + at;
  char* const end = buf.data() + buf.size();
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) *p++ = ',';
    if (!std::isnan(values[i]))
      p = std::to_chars(p, end, values[i], std::chars_format::general, precision).ptr;
  }
  *p++ = '\n';
  return static_cast<std::size_t>(p - buf.data());
}

inline void write_csv_row(std::ostream& out, std::span<const double> values) {
  thread_local std::vector<char> buf;
  const std::size_t n = format_csv_row(buf, 0, values, static_cast<int>(out.precision()));
  out.write(buf.data(), static_cast<std::streamsize>(n));
}

// Rows collected in memory and written in blocks of about `block` bytes: std::filebuf sends
// every write of 1 KiB or more straight to the system (one writev per row of a run's time
// series: ~10 000 system calls per simulated second at 10 kHz). flush() writes what is held;
// the destructor does too (call flush() first where a failed write must be noticed).
class CsvRowBuffer {
 public:
  explicit CsvRowBuffer(std::ostream& out, std::size_t block = std::size_t{1} << 20)
      : out_(out), block_(block) {
    buf_.resize(block_ + 4096);
  }
  ~CsvRowBuffer() { flush(); }
  CsvRowBuffer(const CsvRowBuffer&) = delete;
  CsvRowBuffer& operator=(const CsvRowBuffer&) = delete;

  void add(std::span<const double> values) {
    used_ = format_csv_row(buf_, used_, values, static_cast<int>(out_.precision()));
    if (used_ >= block_) flush();
  }
  void flush() {
    if (used_ > 0) out_.write(buf_.data(), static_cast<std::streamsize>(used_));
    used_ = 0;
  }

 private:
  std::ostream& out_;
  std::size_t block_;
  std::vector<char> buf_;
  std::size_t used_ = 0;
};

}  // namespace railflex::io
