#include "io/case_schema.hpp"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "io/case_keys.hpp"
#include "model/common/errors.hpp"

namespace railflex::io {
namespace {

using Json = nlohmann::ordered_json;

// The schema of one key's value (without its children).
Json value_schema(const CaseKey& k) {
  Json s = Json::object();
  const auto range = [&](Json& t) {
    if (std::isfinite(k.range.lo)) t[k.range.lo_open ? "exclusiveMinimum" : "minimum"] = k.range.lo;
    if (std::isfinite(k.range.hi)) t[k.range.hi_open ? "exclusiveMaximum" : "maximum"] = k.range.hi;
  };
  switch (k.kind) {
    case KeyKind::kNumber:
      s["type"] = "number";
      range(s);
      break;
    case KeyKind::kInteger:
      s["type"] = "integer";
      range(s);
      break;
    case KeyKind::kBoolean:
      s["type"] = "boolean";
      break;
    case KeyKind::kString:
    case KeyKind::kPath:
      s["type"] = "string";
      break;
    case KeyKind::kChoice:
      s["type"] = "string";
      s["enum"] = k.choices;
      break;
    case KeyKind::kNumberArray:
    case KeyKind::kIntegerArray: {
      Json item = {{"type", k.kind == KeyKind::kNumberArray ? "number" : "integer"}};
      range(item);
      s["type"] = "array";
      s["items"] = item;
      break;
    }
    case KeyKind::kNumberOrArray: {
      Json item = {{"type", "number"}};
      range(item);
      s["anyOf"] = Json::array({item, Json{{"type", "array"}, {"items", item}}});
      break;
    }
    case KeyKind::kTable:
      s["type"] = "object";
      break;
    case KeyKind::kTableArray:
      s["type"] = "array";
      s["items"] = {{"type", "object"}};
      break;
    case KeyKind::kTableMap:
      s["type"] = "object";
      s["additionalProperties"] = {{"type", "object"}};
      break;
  }
  return s;
}

std::string description(const CaseKey& k) {
  std::string d = k.description;
  if (!k.unit.empty() && k.unit != "1") d += fmt::format(" [{}]", k.unit);
  d += ".";
  switch (k.presence) {
    case Presence::kRequired:
      d += k.note.empty() ? " Required." : fmt::format(" Required {}.", k.note);
      break;
    case Presence::kDefault:
      d += fmt::format(" Default: {}.", default_text(k.default_value));
      break;
    case Presence::kDerived:
      d += fmt::format(" Default: {}.", k.note);
      break;
    case Presence::kOptional:
      if (!k.note.empty()) d += fmt::format(" Optional: {}.", k.note);
      break;
  }
  if (k.range.bounded()) d += fmt::format(" Range: {}.", k.range.text());
  if (!k.when.empty()) d += fmt::format(" Read when {}.", k.when);
  return d;
}

Json default_value(const KeyDefault& v) {
  if (const auto* x = std::get_if<double>(&v)) return *x;
  if (const auto* x = std::get_if<std::int64_t>(&v)) return *x;
  if (const auto* x = std::get_if<bool>(&v)) return *x;
  if (const auto* x = std::get_if<std::string>(&v)) return *x;
  return nullptr;
}

// The object schema that holds the keys of a table node: the node itself, its array items or
// its map values.
Json& members(Json& node) {
  if (node.value("type", "") == "array") return node["items"];
  if (node.contains("additionalProperties") && node["additionalProperties"].is_object())
    return node["additionalProperties"];
  return node;
}

Json& child(Json& parent, const std::string& segment) {
  if (segment == "<name>") return parent["additionalProperties"];  // a map's value
  Json& m = members(parent);
  const std::string name =
      segment.ends_with("[]") ? segment.substr(0, segment.size() - 2) : segment;
  return m["properties"][name];
}

void close_objects(Json& node) {
  if (!node.is_object()) return;
  if (node.contains("properties")) {
    if (!node.contains("additionalProperties")) node["additionalProperties"] = false;
    for (auto& [name, sub] : node["properties"].items()) close_objects(sub);
  }
  if (node.contains("items")) close_objects(node["items"]);
  if (node.contains("additionalProperties")) close_objects(node["additionalProperties"]);
}

// The table node of every key, filled in table order (tables come before their keys).
Json key_tree() {
  Json root = {{"type", "object"}, {"properties", Json::object()}};
  // Tables whose keys a file may supply (a path key: preset, rail section, wheelset geometry,
  // contact geometry, modal file): their required keys are not required in the schema.
  std::vector<std::string> supplied;
  for (const auto& k : case_keys())
    if (k.kind == KeyKind::kPath) supplied.push_back(k.key.substr(0, k.key.rfind('.')));
  const auto may_be_supplied = [&](const std::string& key) {
    for (const auto& t : supplied)
      if (key.starts_with(t + ".")) return true;
    return false;
  };
  for (const auto& k : case_keys()) {
    std::vector<std::string> segments;
    for (std::size_t start = 0;;) {
      const auto dot = k.key.find('.', start);
      segments.push_back(k.key.substr(start, dot - start));
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    Json* parent = &root;
    for (std::size_t i = 0; i + 1 < segments.size(); ++i) parent = &child(*parent, segments[i]);
    Json& node = child(*parent, segments.back());
    const Json keep = node;  // children added before (none in table order; kept all the same)
    node = value_schema(k);
    node["description"] = description(k);
    if (!k.unit.empty()) node["x-unit"] = k.unit;
    if (k.presence == Presence::kDefault) node["default"] = default_value(k.default_value);
    if (keep.is_object())
      for (auto& [name, sub] : keep.items()) members(node)[name] = sub;
    if (k.presence == Presence::kRequired && k.note.empty() && k.when.empty() &&
        !may_be_supplied(k.key) && segments.back() != "<name>")
      members(*parent)["required"].push_back(segments.back());
  }
  close_objects(root);
  return root;
}

}  // namespace

const std::vector<std::string>& case_schema_kinds() {
  static const std::vector<std::string> kinds = {"case",  "vehicle", "irregularity",
                                                 "track", "rail",    "wheelset"};
  return kinds;
}

std::string case_schema_json(std::string_view kind) {
  const Json tree = key_tree();
  Json s;
  std::string title;
  if (kind == "case") {
    s = tree;
    title = "railflex run case";
  } else if (kind == "vehicle" || kind == "irregularity") {
    s = {{"type", "object"},
         {"properties", {{std::string(kind), tree["properties"][std::string(kind)]}}},
         {"additionalProperties", false}};
    title = fmt::format("railflex {} file", kind);
  } else if (kind == "track" || kind == "rail" || kind == "wheelset") {
    const Json& track = tree["properties"]["track"];
    s = kind == "track"  ? track
        : kind == "rail" ? track["properties"]["rail"]
                         : tree["properties"]["wheelset"]["properties"]["fe"];
    title = fmt::format("railflex {} file", kind == "rail" ? "rail section" : std::string(kind));
  } else {
    throw InputError(fmt::format("schema kind '{}': expected one of {}", kind,
                                 fmt::join(case_schema_kinds(), ", ")));
  }
  Json out = {{"$schema", "http://json-schema.org/draft-07/schema#"},
              {"title", title},
              {"description",
               "Generated by `railflex schema` from the key table (io/case_keys.cpp); units SI. "
               "Checks between keys are made by the case reader (docs/run.md)."}};
  for (auto& [name, sub] : s.items())
    if (name != "description") out[name] = sub;
  return out.dump(2) + "\n";
}

}  // namespace railflex::io
