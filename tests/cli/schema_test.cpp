// `railflex schema`: the JSON Schema holds every key of the key table (io/case_keys.hpp) with its
// type, unit, default and range, refuses unknown keys, and marks required only what no preset
// can supply. (The shipped cases are validated against it in tests/python/test_schema.py.)

#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "io/case_keys.hpp"
#include "support/cli_runner.hpp"

using railflex::io::CaseKey;
using railflex::io::KeyKind;
using railflex::io::Presence;
using railflex::testing::run_cli;
using Json = nlohmann::json;

namespace {

// The schema node of a key in the key-table notation, or nullptr.
const Json* find_node(const Json& root, const std::string& key) {
  const Json* node = &root;
  std::size_t start = 0;
  for (;;) {
    const auto dot = key.find('.', start);
    std::string seg = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    // The object that holds a table's keys: the table itself, its array items, its map values.
    const Json* holder = node;
    if (node->value("type", "") == "array" && node->contains("items")) holder = &(*node)["items"];
    if (seg == "<name>") {
      if (!node->contains("additionalProperties") || !(*node)["additionalProperties"].is_object())
        return nullptr;
      node = &(*node)["additionalProperties"];
    } else {
      if (seg.ends_with("[]")) seg.resize(seg.size() - 2);
      if (!holder->contains("properties") || !(*holder)["properties"].contains(seg)) return nullptr;
      node = &(*holder)["properties"][seg];
    }
    if (dot == std::string::npos) return node;
    start = dot + 1;
  }
}

std::string json_type(KeyKind k) {
  switch (k) {
    case KeyKind::kNumber:
      return "number";
    case KeyKind::kInteger:
      return "integer";
    case KeyKind::kBoolean:
      return "boolean";
    case KeyKind::kString:
    case KeyKind::kPath:
    case KeyKind::kChoice:
      return "string";
    case KeyKind::kNumberArray:
    case KeyKind::kIntegerArray:
    case KeyKind::kTableArray:
      return "array";
    case KeyKind::kTable:
    case KeyKind::kTableMap:
      return "object";
    case KeyKind::kNumberOrArray:
      return "";  // anyOf
  }
  return "";
}

}  // namespace

TEST_CASE("schema: every key of the table, with its type, unit, default and range") {
  const auto r = run_cli("schema");
  REQUIRE(r.code == 0);
  const Json schema = Json::parse(r.out);
  CHECK(schema["$schema"] == "http://json-schema.org/draft-07/schema#");
  CHECK(schema["additionalProperties"] == false);
  std::size_t checked = 0;
  for (const CaseKey& k : railflex::io::case_keys()) {
    INFO(k.key);
    const Json* node = find_node(schema, k.key);
    REQUIRE(node != nullptr);
    const std::string type = json_type(k.kind);
    if (type.empty())
      CHECK((*node)["anyOf"].size() == 2);
    else
      CHECK((*node)["type"] == type);
    CHECK_THAT((*node)["description"].get<std::string>(),
               Catch::Matchers::StartsWith(k.description));
    if (!k.unit.empty()) CHECK((*node)["x-unit"] == k.unit);
    if (k.kind == KeyKind::kChoice) CHECK((*node)["enum"] == k.choices);
    if (k.presence == Presence::kDefault) {
      const Json& d = (*node)["default"];
      if (const auto* v = std::get_if<double>(&k.default_value)) CHECK(d.get<double>() == *v);
      if (const auto* v = std::get_if<std::int64_t>(&k.default_value))
        CHECK(d.get<std::int64_t>() == *v);
      if (const auto* v = std::get_if<bool>(&k.default_value)) CHECK(d.get<bool>() == *v);
      if (const auto* v = std::get_if<std::string>(&k.default_value))
        CHECK(d.get<std::string>() == *v);
    } else {
      CHECK_FALSE(node->contains("default"));
    }
    if (k.kind == KeyKind::kNumber || k.kind == KeyKind::kInteger) {
      if (std::isfinite(k.range.lo))
        CHECK((*node)[k.range.lo_open ? "exclusiveMinimum" : "minimum"].get<double>() ==
              k.range.lo);
      else
        CHECK_FALSE((node->contains("minimum") || node->contains("exclusiveMinimum")));
      if (std::isfinite(k.range.hi))
        CHECK((*node)[k.range.hi_open ? "exclusiveMaximum" : "maximum"].get<double>() ==
              k.range.hi);
    }
    if (k.kind == KeyKind::kTable) CHECK((*node)["additionalProperties"] == false);
    ++checked;
  }
  CHECK(checked == railflex::io::case_keys().size());
}

TEST_CASE("schema: required only where no preset or data file can supply the key") {
  const Json schema = Json::parse(run_cli("schema").out);
  const auto has = [](const Json& list, const std::string& name) {
    for (const auto& x : list)
      if (x == name) return true;
    return false;
  };
  // A case must give [vehicle], [track] and [run] and the run's speed, t_end and sample rate.
  for (const char* top : {"vehicle", "track", "run"}) CHECK(has(schema["required"], top));
  const Json& run = schema["properties"]["run"];
  for (const char* key : {"speed", "t_end", "sample_rate"}) CHECK(has(run["required"], key));
  // vehicle.preset may supply every vehicle key: none of them is required in the schema.
  CHECK_FALSE(schema["properties"]["vehicle"].contains("required"));
  CHECK_FALSE(has(schema["required"], "solver"));
}

TEST_CASE("schema: part files and a bad kind") {
  for (const char* kind : {"vehicle", "irregularity", "track", "rail", "wheelset"}) {
    INFO(kind);
    const auto r = run_cli(std::string("schema --kind ") + kind);
    REQUIRE(r.code == 0);
    CHECK(Json::parse(r.out)["type"] == "object");
  }
  const Json rail = Json::parse(run_cli("schema --kind rail").out);
  CHECK(rail["properties"]["youngs_modulus"]["x-unit"] == "Pa");
  const auto bad = run_cli("schema --kind bogie");
  CHECK(bad.code == 2);
  CHECK_THAT(bad.err, Catch::Matchers::Contains("schema kind 'bogie'"));
}
