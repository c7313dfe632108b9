#include "io/toml_text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

namespace railflex::io {

bool toml_bare_key_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-';
}

std::string join_key(const std::string& prefix, std::string_view key) {
  return prefix.empty() ? std::string(key) : prefix + "." + std::string(key);
}

namespace {

std::string quote_key(std::string_view k) {
  const bool bare = !k.empty() && std::all_of(k.begin(), k.end(), toml_bare_key_char);
  if (bare) return std::string(k);
  std::string s = "\"";
  for (char c : k) {
    if (c == '"' || c == '\\') s += '\\';
    s += c;
  }
  return s + "\"";
}

std::string quote_string(std::string_view v) {
  std::string s = "\"";
  for (unsigned char c : v) {
    switch (c) {
      case '"':
        s += "\\\"";
        break;
      case '\\':
        s += "\\\\";
        break;
      case '\n':
        s += "\\n";
        break;
      case '\t':
        s += "\\t";
        break;
      case '\r':
        s += "\\r";
        break;
      default:
        if (c < 0x20 || c == 0x7f)
          s += fmt::format("\\u{:04x}", static_cast<unsigned>(c));
        else
          s += static_cast<char>(c);
    }
  }
  return s + "\"";
}

// Shortest text that reads back as the same double (std::to_chars), always a TOML float.
std::string format_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

std::string format_inline_table(const toml::table& t) {
  std::string s = "{ ";
  bool first = true;
  for (const auto& [k, v] : t) {
    s += (first ? "" : ", ") + quote_key(k.str()) + " = " + toml_value_text(v);
    first = false;
  }
  return s + (first ? "}" : " }");
}

}  // namespace

std::string toml_value_text(const toml::node& n) {
  if (auto v = n.value_exact<std::string>()) return quote_string(*v);
  if (auto v = n.value_exact<std::int64_t>()) return std::to_string(*v);
  if (auto v = n.value_exact<double>()) return format_double(*v);
  if (auto v = n.value_exact<bool>()) return *v ? "true" : "false";
  if (const auto* a = n.as_array()) {
    std::string s = "[";
    for (std::size_t i = 0; i < a->size(); ++i) s += (i ? ", " : "") + toml_value_text(*a->get(i));
    return s + "]";
  }
  if (const auto* t = n.as_table()) return format_inline_table(*t);
  std::ostringstream os;  // dates and times: toml++'s own form
  if (const auto* d = n.as_date()) os << *d;
  if (const auto* d = n.as_time()) os << *d;
  if (const auto* d = n.as_date_time()) os << *d;
  return os.str();
}

namespace {

struct Writer {
  const std::map<std::string, std::string>* leaf_notes;
  const std::map<std::string, std::vector<std::string>>* table_notes;
  std::ostringstream out;

  void comments(const std::string& key) {
    const auto it = table_notes->find(key);
    if (it == table_notes->end()) return;
    for (const auto& line : it->second) out << "# " << line << '\n';
  }
  std::string trailing(const std::string& key) const {
    const auto it = leaf_notes->find(key);
    return it == leaf_notes->end() || it->second.empty() ? "" : "  # " + it->second;
  }
  static bool is_aot(const toml::node& n) {
    const auto* a = n.as_array();
    return a && !a->empty() && a->is_array_of_tables();
  }
  // A table: `path` is its dotted key (with array indices, for the notes), `hpath` its header
  // name (quoted parts, no indices), `aot` whether it is an element of an array of tables.
  void table(const toml::table& t, const std::string& path, const std::string& hpath, bool aot,
             const std::vector<std::string>& order) {
    bool has_leaf = false;
    for (const auto& [k, v] : t) has_leaf = has_leaf || (!v.is_table() && !is_aot(v));
    const bool noted = table_notes->count(path) > 0;
    if (!hpath.empty() && (has_leaf || noted || t.empty() || aot)) {
      out << '\n';
      comments(path);
      out << (aot ? "[[" : "[") << hpath << (aot ? "]]" : "]") << '\n';
    } else if (noted) {
      out << '\n';
      comments(path);
    }
    for (const auto& [k, v] : t) {
      if (v.is_table() || is_aot(v)) continue;
      const std::string key = join_key(path, k.str());
      out << quote_key(k.str()) << " = " << toml_value_text(v) << trailing(key) << '\n';
    }
    std::vector<std::string> names;
    for (const auto& o : order)
      if (t.contains(o)) names.push_back(o);
    for (const auto& [k, v] : t)
      if (std::find(names.begin(), names.end(), k.str()) == names.end())
        names.emplace_back(k.str());
    for (const auto& name : names) {
      const toml::node& v = *t.get(name);
      const std::string key = join_key(path, name);
      const std::string hkey = hpath.empty() ? quote_key(name) : hpath + "." + quote_key(name);
      if (const auto* sub = v.as_table()) {
        table(*sub, key, hkey, false, {});
      } else if (is_aot(v)) {
        const auto& arr = *v.as_array();
        for (std::size_t i = 0; i < arr.size(); ++i)
          table(*arr.get(i)->as_table(), fmt::format("{}[{}]", key, i), hkey, true, {});
      }
    }
  }
};

}  // namespace

std::string toml_text(const toml::table& table,
                      const std::map<std::string, std::string>& leaf_notes,
                      const std::map<std::string, std::vector<std::string>>& table_notes,
                      const std::string& header, const std::vector<std::string>& root_order) {
  Writer w{&leaf_notes, &table_notes, {}};
  std::istringstream lines(header);
  for (std::string line; std::getline(lines, line);) w.out << "# " << line << '\n';
  w.table(table, "", "", false, root_order);
  return w.out.str();
}

}  // namespace railflex::io
