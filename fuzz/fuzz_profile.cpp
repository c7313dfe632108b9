// libFuzzer target: the profile readers. The first byte chooses the reader (even: SIMPACK
// .prw/.prr, odd: two-column y z [mm]) and the rest is the file; the points then go through the
// wheel and the rail profile processing (contact range, top, gauge point, spline).
#include "fuzz/fuzz_support.hpp"
#include "io/profile_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace railflex;
  if (size < 1) return 0;
  const bool simpack = data[0] % 2 == 0;
  const auto path =
      fuzz::scratch_file(fuzz::text_of(data + 1, size - 1), simpack ? ".prw" : ".txt");
  fuzz::expect_clean([&] { io::load_wheel_profile(path.string()); });
  if (simpack) {
    const auto rail = fuzz::scratch_file(fuzz::text_of(data + 1, size - 1), ".prr");
    fuzz::expect_clean([&] { io::load_rail_profile(rail.string(), 0.025, 0.0); });
  } else {
    fuzz::expect_clean([&] { io::load_rail_profile(path.string(), 0.025, 0.0); });
  }
  return 0;
}
