// libFuzzer target: the modal JSON reader (io/modal_file.cpp).
#include "fuzz/fuzz_support.hpp"
#include "io/modal_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace railflex;
  const std::string text = fuzz::text_of(data, size);
  fuzz::expect_clean([&] {
    const auto d = io::parse_modal_json(text, "fuzz.json");
    (void)io::modal_data_to_json(d);  // and back
  });
  return 0;
}
