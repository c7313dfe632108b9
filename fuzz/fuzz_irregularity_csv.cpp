// libFuzzer target: the measured irregularity CSV reader (io/irregularity_file.cpp), and the
// tabulated irregularity it builds evaluated across its range.
#include "fuzz/fuzz_support.hpp"
#include "io/irregularity_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace railflex;
  const std::string text = fuzz::text_of(data, size);
  fuzz::expect_clean([&] {
    const auto irr = io::parse_irregularity_csv(text, "fuzz.csv");
    const double a = irr.x_begin(), b = irr.x_end();
    for (double f : {-0.5, 0.0, 0.25, 0.5, 0.999, 1.0, 2.0}) {
      model::RailOffsets out{};
      irr.add_to(a + f * (b - a), out);
    }
  });
  return 0;
}
