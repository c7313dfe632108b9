// libFuzzer target: the Δr table reader of `railflex conicity --dr-table` and the EN 15302
// equivalent conicity formed from it.
#include "fuzz/fuzz_support.hpp"
#include "io/profile_files.hpp"
#include "model/contact/geometry_conicity.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace railflex;
  const auto path = fuzz::scratch_file(fuzz::text_of(data, size), ".txt");
  fuzz::expect_clean([&] {
    const auto t = io::read_dr_table(path);
    for (double a : {0.001, 0.003, 0.006})
      fuzz::expect_clean([&] { model::equivalent_conicity_en15302(t.y, t.dr, a); });
    fuzz::expect_clean([&] { model::equivalent_conicity_harmonic(t.y, t.dr, 0.003); });
  });
  return 0;
}
