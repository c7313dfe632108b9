// libFuzzer target: the measured CSV reader (io/measurement_file.cpp) with the channel named
// in the second header field, over the whole time range and over [0, 1] s.
#include "fuzz/fuzz_support.hpp"
#include "io/measurement_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace railflex;
  const std::string text = fuzz::text_of(data, size);
  const auto eol = text.find('\n');
  const std::string header = text.substr(0, eol);
  const auto comma = header.find(',');
  std::string channel = comma == std::string::npos ? "x" : header.substr(comma + 1);
  channel = channel.substr(0, channel.find(','));
  const auto path = fuzz::scratch_file(text, ".csv");
  fuzz::expect_clean([&] { io::read_measurement_csv(path, {channel}, -1e300, 1e300); });
  fuzz::expect_clean([&] { io::read_measurement_csv(path, {channel}, 0.0, 1.0); });
  return 0;
}
