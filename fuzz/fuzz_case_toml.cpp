// libFuzzer target: the case/preset TOML loader with --set. Input: TOML text, optionally
// followed by a line "#--set" and one key=value override per line. The text is parsed, the
// overrides applied, the vehicle, track, wheelset FE and irregularity tables read through the
// key table (io/case_keys.cpp), the unknown keys checked and the resolved text written
// (irregularities with a tabulate_step are not read: their table costs seconds).
#include <sstream>
#include <vector>

#include "fuzz/fuzz_support.hpp"
#include "io/case_file.hpp"
#include "io/excitation_file.hpp"
#include "io/track_file.hpp"
#include "io/vehicle_file.hpp"
#include "io/wheelset_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace railflex;
  std::string text = fuzz::text_of(data, size);
  std::vector<std::string> sets;
  if (const auto at = text.find("\n#--set\n"); at != std::string::npos) {
    std::istringstream in(text.substr(at + 8));
    for (std::string line; std::getline(in, line);)
      if (!line.empty()) sets.push_back(line);
    text.resize(at + 1);
  }
  fuzz::expect_clean([&] {
    auto file = io::CaseFile::parse(text, "fuzz.toml");
    file.apply_overrides(sets);
    const io::CaseTable root = file.root();
    if (root.has("vehicle")) fuzz::expect_clean([&] { io::read_vehicle(root.table("vehicle")); });
    if (root.has("track"))
      fuzz::expect_clean([&] { io::read_track_tables(root.table("track"), "fuzz"); });
    if (root.has("wheelset") && root.table("wheelset").has("fe"))
      fuzz::expect_clean(
          [&] { io::read_wheelset_tables(root.table("wheelset").table("fe"), "fuzz"); });
    // A tabulated PSD irregularity is real work (seconds for a paper case): not per execution.
    if (text.find("tabulate_step") == std::string::npos)
      fuzz::expect_clean([&] { io::read_case_irregularities(root, "/nonexistent"); });
    fuzz::expect_clean([&] { file.check_all_used(); });
    (void)file.resolved_text(
        "fuzz", {"vehicle", "track", "contact", "wheelset", "irregularity", "run", "solver"});
  });
  return 0;
}
