// The key table (io/case_keys.hpp): consistent entries, docs/case-keys.md is its generated text,
// and the readers read exactly its keys (every shipped case and irregularity file, with the
// variants that reach the keys read only sometimes).
#include "io/case_keys.hpp"

#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "io/case_file.hpp"
#include "io/excitation_file.hpp"
#include "io/modal_file.hpp"
#include "io/run_case.hpp"
#include "model/common/errors.hpp"
#include "model/contact/creep_laws.hpp"
#include "model/contact/hertz.hpp"
#include "model/excitation/irregularity.hpp"
#include "model/excitation/spectra.hpp"
#include "support/cli_runner.hpp"
#include "support/modal_data.hpp"

using Catch::Matchers::Contains;
using railflex::io::CaseKey;
using railflex::io::KeyKind;
using railflex::io::Presence;
namespace fs = std::filesystem;

namespace {

const fs::path kSrc = RAILFLEX_SOURCE_DIR;

bool numeric(KeyKind k) {
  return k == KeyKind::kNumber || k == KeyKind::kInteger || k == KeyKind::kNumberArray ||
         k == KeyKind::kIntegerArray || k == KeyKind::kNumberOrArray;
}

bool is_table(KeyKind k) {
  return k == KeyKind::kTable || k == KeyKind::kTableArray || k == KeyKind::kTableMap;
}

// The key of the table holding `key` ("a.b[].c" -> "a.b", "a.<name>" -> "a"), "" at the top.
std::string parent_of(const std::string& key) {
  const auto cut = key.find_last_of('.');
  if (cut == std::string::npos) return "";
  std::string p = key.substr(0, cut);
  if (p.size() > 2 && p.compare(p.size() - 2, 2, "[]") == 0) p.resize(p.size() - 2);
  return p;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("case keys: every entry is consistent", "[io][keys]") {
  std::set<std::string> seen;
  for (const CaseKey& k : railflex::io::case_keys()) {
    INFO(k.key);
    CHECK(seen.insert(k.key).second);  // unique
    CHECK_FALSE(k.description.empty());
    if (numeric(k.kind))
      CHECK_FALSE(k.unit.empty());  // SI unit, "1" for dimensionless
    else
      CHECK(k.unit.empty());
    if (!numeric(k.kind)) CHECK_FALSE(k.range.bounded());
    // Every key sits in a table of the table.
    if (const std::string p = parent_of(k.key); !p.empty()) {
      const CaseKey* parent = railflex::io::find_case_key(p);
      REQUIRE(parent);
      CHECK(is_table(parent->kind));
      CHECK((parent->kind == KeyKind::kTableArray) == (k.key.compare(p.size(), 3, "[].") == 0));
      CHECK((parent->kind == KeyKind::kTableMap) == (k.key.substr(p.size()) == ".<name>"));
    }
    if (k.kind == KeyKind::kChoice) {
      CHECK_FALSE(k.choices.empty());
      CHECK_FALSE(k.noun.empty());
    } else {
      CHECK(k.choices.empty());
    }
    if (k.presence == Presence::kDerived) CHECK_FALSE(k.note.empty());
    if (k.presence != Presence::kDefault) {
      CHECK(std::holds_alternative<std::monostate>(k.default_value));
      continue;
    }
    // A default of the key's kind, inside its range, among its choices.
    switch (k.kind) {
      case KeyKind::kNumber: {
        const auto* v = std::get_if<double>(&k.default_value);
        REQUIRE(v);
        CHECK(k.range.contains(*v));
        break;
      }
      case KeyKind::kInteger: {
        const auto* v = std::get_if<std::int64_t>(&k.default_value);
        REQUIRE(v);
        CHECK(k.range.contains(static_cast<double>(*v)));
        break;
      }
      case KeyKind::kBoolean:
        CHECK(std::holds_alternative<bool>(k.default_value));
        break;
      case KeyKind::kString:
      case KeyKind::kPath:
        CHECK(std::holds_alternative<std::string>(k.default_value));
        break;
      case KeyKind::kChoice: {
        const auto* v = std::get_if<std::string>(&k.default_value);
        REQUIRE(v);
        CHECK(std::find(k.choices.begin(), k.choices.end(), *v) != k.choices.end());
        break;
      }
      default:
        FAIL("no default for arrays and tables");
    }
  }
  CHECK_THROWS_AS(railflex::io::case_key("run.sped"), std::logic_error);
}

TEST_CASE("case keys: the choices are the names the model parses", "[io][keys]") {
  using railflex::io::case_key;
  for (const auto& name : case_key("contact.creep").choices) {
    railflex::model::CreepLaw law;
    CHECK(railflex::model::parse_creep_law(name.c_str(), law));
  }
  for (const auto& name : case_key("contact.normal").choices) {
    railflex::model::NormalModel m;
    CHECK(railflex::model::parse_normal_model(name.c_str(), m));
  }
  for (const auto& name : case_key("irregularity.<name>.component").choices)
    CHECK_NOTHROW(railflex::model::parse_component(name));
  for (const auto& name : case_key("irregularity.<name>.spectrum").choices)
    CHECK_NOTHROW(railflex::model::parse_spectrum_family(name));
}

TEST_CASE("case keys: docs/case-keys.md is the generated reference", "[io][keys]") {
  // Regenerate with: railflex keys > docs/case-keys.md
  const std::string generated = railflex::io::case_keys_markdown();
  CHECK(slurp(kSrc / "docs/case-keys.md") == generated);
  const auto cli = railflex::testing::run_cli("keys");
  CHECK(cli.code == 0);
  CHECK(cli.out == generated);
  // Every key is in it.
  for (const CaseKey& k : railflex::io::case_keys())
    CHECK_THAT(generated, Contains("| `" + k.key + "` |"));
}

TEST_CASE("case keys: the readers read exactly the keys of the table", "[io][keys]") {
  std::set<std::string> read;
  const auto add = [&](const std::set<std::string>& keys) {
    read.insert(keys.begin(), keys.end());
  };
  // Every shipped run case, and variants for the keys read only with another law or file. PSD
  // irregularities are read untabulated (tabulate_step = 0; the keys are read all the same), to
  // keep this test short.
  for (const char* dir : {"cases/paper", "cases/examples"})
    for (const auto& e : fs::directory_iterator(kSrc / dir))
      if (e.path().extension() == ".toml") {
        std::vector<std::string> sets;
        const auto raw = railflex::io::CaseFile::load(e.path());
        if (const auto* irr = raw.table()["irregularity"].as_table())
          for (const auto& [name, t] : *irr)
            if (t.as_table() && t.as_table()->get("tabulate_step"))
              sets.push_back(fmt::format("irregularity.{}.tabulate_step=0", name.str()));
        add(railflex::io::load_run_case(e.path(), sets).keys_read);
      }
  const fs::path model1 = kSrc / "cases/paper/sleeper-300-model1.toml";
  for (const char* law : {"fastsim", "polach"})
    add(railflex::io::load_run_case(model1, {fmt::format("contact.creep=\"{}\"", law)}).keys_read);
  // A modal file of the CRH380A-type wheelset's interface (rigid-body data as the vehicle's).
  const auto m =
      railflex::testing::one_mode_modal_data(0.7465, 0.43, 1.0, 1850.0, {967.0, 123.0, 967.0});
  const fs::path modal = fs::temp_directory_path() / "railflex_case_keys_modal.json";
  railflex::io::write_modal_file(modal, m);
  const fs::path modal_case = fs::temp_directory_path() / "railflex_case_keys_modal.toml";
  std::ofstream(modal_case)
      << "[vehicle]\npreset = \"" << (kSrc / "cases/vehicles/crh380a.toml").string()
      << "\"\n[track]\nkind = \"rigid\"\nlength = 100.0\n[contact]\ngeometry = \""
      << (kSrc / "cases/geometry/crh.toml").string() << "\"\n[wheelset]\nmodel = 3\nmodal_file = \""
      << modal.string() << "\"\n[run]\nspeed = 50.0\nt_end = 0.5\nsample_rate = 1000.0\n";
  add(railflex::io::load_run_case(modal_case).keys_read);
  // Per-mode overrides.
  add(railflex::io::load_run_case(
          modal_case, {"wheelset.mode.1.frequency_hz=130", "wheelset.mode.1.damping_ratio=0.02"})
          .keys_read);
  // The irregularity part files (every type and spectrum family).
  for (const auto& e : fs::directory_iterator(kSrc / "cases/irregularities"))
    if (e.path().extension() == ".toml") {
      auto f = railflex::io::CaseFile::load(e.path());
      for (const auto& [name, t] : *f.table()["irregularity"].as_table())
        if (t.as_table()->get("tabulate_step"))
          f.apply_overrides({fmt::format("irregularity.{}.tabulate_step=0", name.str())});
      railflex::io::read_case_irregularities(f.root(), e.path().parent_path());
      f.check_all_used();
      add(f.keys_read());
    }

  std::set<std::string> table;
  for (const CaseKey& k : railflex::io::case_keys()) table.insert(k.key);
  for (const auto& k : read) {
    INFO("read but not in the table: " << k);
    CHECK(table.count(k));
  }
  for (const auto& k : table) {
    INFO("in the table but read by no reader: " << k);
    CHECK(read.count(k));
  }
}

TEST_CASE("case keys: messages name file, line, key, expected form, unit and range", "[io][keys]") {
  auto f = railflex::io::CaseFile::parse(
      "[run]\nspeed = -1.0\nt_end = \"long\"\n[track]\nkind = \"flexible\"\n[solver]\n"
      "max_order = 2.5\n",
      "k.toml");
  const auto run = f.root().table("run");
  CHECK_THROWS_WITH(run.get<double>("speed"),
                    Contains("k.toml:2: run.speed must be in [0.1, 200] m/s, got -1") &&
                        Contains("forward speed"));
  CHECK_THROWS_WITH(
      run.get<double>("t_end"),
      Contains("k.toml:3: run.t_end must be a number > 0 in s") && Contains("got \"long\""));
  CHECK_THROWS_WITH(run.get<double>("sample_rate"),
                    Contains("missing key 'run.sample_rate'") && Contains("> 0 in Hz"));
  CHECK_THROWS_WITH(f.root().table("track").get<std::string>("kind"),
                    Contains("k.toml:5: track.kind = \"flexible\": unknown track kind, expected "
                             "one of fe, rigid"));
  CHECK_THROWS_WITH(f.root().table("solver").get<int>("max_order"),
                    Contains("k.toml:7: solver.max_order must be an integer in [1, 5]"));
  // A default comes from the table and is written into the resolved text.
  CHECK(run.get<double>("fade_in") == 2.0);
  CHECK_THAT(f.resolved_text(), Contains("fade_in = 2.0  # default"));
  // Reading a key the table lacks, or a fixed-default key with a derived default, is a bug.
  CHECK_THROWS_AS(run.get<double>("sped"), std::logic_error);
  CHECK_THROWS_AS(run.get<double>("transient", 0.0), std::logic_error);
  CHECK_THROWS_AS(run.get<std::string>("speed"), std::logic_error);
}
