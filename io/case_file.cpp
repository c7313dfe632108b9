#include "io/case_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "io/case_keys.hpp"
#include "io/input_file.hpp"
#include "io/sha256.hpp"
#include "io/toml_text.hpp"
#include "model/common/errors.hpp"

namespace railflex::io {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

namespace {

void collect_leaves(const toml::table& t, const std::string& prefix,
                    std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (const auto& [k, v] : t) {
    const std::string key = join_key(prefix, k.str());
    if (const auto* sub = v.as_table()) {
      collect_leaves(*sub, key, out);
    } else if (const auto* arr = v.as_array(); arr && arr->is_array_of_tables()) {
      for (std::size_t i = 0; i < arr->size(); ++i)
        collect_leaves(*arr->get(i)->as_table(), fmt::format("{}[{}]", key, i), out);
    } else {
      out.emplace_back(key, &v);
    }
  }
}

// One part of a dotted key: a name and the array indices after it ("segments[2]").
struct KeyPart {
  std::string name;
  std::vector<std::size_t> index;
};

// "a.b[2].c" -> {a}, {b, [2]}, {c}. `what` names the key in messages (e.g. "--set 'a.b=1'").
std::vector<KeyPart> split_key(std::string_view key, std::string_view what) {
  auto bad = [&](std::string_view why) {
    return InputError(fmt::format(
        "{}: {}; expected a dotted key of bare names (letters, digits, _ and -) with optional "
        "0-based array indices, e.g. track.pad.kz or wheelset.modes[1]",
        what, why));
  };
  std::vector<KeyPart> parts;
  std::size_t i = 0;
  while (true) {
    KeyPart p;
    while (i < key.size() && toml_bare_key_char(key[i])) p.name += key[i++];
    if (p.name.empty()) throw bad(fmt::format("empty or invalid name at position {}", i + 1));
    while (i < key.size() && key[i] == '[') {
      const std::size_t close = key.find(']', i);
      if (close == std::string_view::npos) throw bad("'[' without ']'");
      const std::string_view digits = key.substr(i + 1, close - i - 1);
      std::size_t n = 0;
      const auto r = std::from_chars(digits.data(), digits.data() + digits.size(), n);
      if (digits.empty() || r.ec != std::errc() || r.ptr != digits.data() + digits.size())
        throw bad(fmt::format("'[{}]' is not an array index (an integer >= 0)", digits));
      p.index.push_back(n);
      i = close + 1;
    }
    parts.push_back(std::move(p));
    if (i == key.size()) break;
    if (key[i] != '.') throw bad(fmt::format("unexpected '{}' at position {}", key[i], i + 1));
    ++i;
  }
  return parts;
}

// The node a part's indices lead to, starting at `n` (the node of part.name).
toml::node* follow_index(toml::node* n, const KeyPart& part, std::string_view what) {
  std::string sofar = part.name;
  for (std::size_t k : part.index) {
    auto* arr = n ? n->as_array() : nullptr;
    if (!arr)
      throw InputError(fmt::format("{}: '{}' is not an array, it cannot be indexed", what, sofar));
    if (k >= arr->size())
      throw InputError(
          fmt::format("{}: index {} is out of range: '{}' has {} element{} (0-based "
                      "indices 0..{})",
                      what, k, sofar, arr->size(), arr->size() == 1 ? "" : "s",
                      arr->size() == 0 ? 0 : arr->size() - 1));
    n = arr->get(k);
    sofar += fmt::format("[{}]", k);
  }
  return n;
}

// The table at the parts' path below `t`, created where missing (not through arrays).
toml::table* walk_tables(toml::table* t, const std::vector<KeyPart>& parts, std::size_t count,
                         std::string_view what) {
  for (std::size_t i = 0; i < count; ++i) {
    const KeyPart& part = parts[i];
    toml::node* n = t->get(part.name);
    if (!n) {
      if (!part.index.empty())
        throw InputError(fmt::format("{}: there is no array '{}' to index", what, part.name));
      n = &t->insert_or_assign(part.name, toml::table{}).first->second;
    }
    n = follow_index(n, part, what);
    t = n->as_table();
    if (!t) throw InputError(fmt::format("{}: '{}' is not a table", what, part.name));
  }
  return t;
}

// True when an indexed part of the key names an array that does not exist (yet): a preset
// merged later may bring it (CaseFile::merge applies such overrides then).
bool indexes_missing_array(const toml::table* t, const std::vector<KeyPart>& parts) {
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const toml::node* n = t ? t->get(parts[i].name) : nullptr;
    if (!n)
      return std::any_of(parts.begin() + static_cast<std::ptrdiff_t>(i), parts.end(),
                         [](const KeyPart& p) { return !p.index.empty(); });
    for (std::size_t k : parts[i].index) {
      const auto* arr = n->as_array();
      if (!arr || k >= arr->size()) return false;  // reported by apply_overrides
      n = arr->get(k);
    }
    t = n->as_table();
  }
  return false;
}

}  // namespace

// --- CaseTable --------------------------------------------------------------------------------

const std::filesystem::path& CaseTable::file() const { return owner_->path_; }

std::string CaseTable::full_key(std::string_view key) const { return join_key(prefix_, key); }

std::string CaseTable::where(std::string_view key) const {
  const toml::node* n = key.empty() ? static_cast<const toml::node*>(table_) : node(key);
  return owner_->where_of(key.empty() ? prefix_ : full_key(key), n);
}

const toml::node* CaseTable::node(std::string_view key) const { return table_->get(key); }

void CaseTable::mark(std::string_view key) const { owner_->used_.insert(full_key(key)); }

void CaseTable::allow(std::string_view key) const { mark(key); }

void CaseTable::apply_default(std::string_view key, toml::node&& value) const {
  value.visit([&](auto&& v) { table_->insert_or_assign(key, std::move(v)); });
  owner_->origin_[full_key(key)] = {
      fmt::format("{} (default of '{}')", file().string(), full_key(key)), "default"};
}

std::filesystem::path CaseTable::data_file(std::string_view key,
                                           const std::filesystem::path& base_dir,
                                           const std::string& role) const {
  namespace fs = std::filesystem;
  const std::string given = get<std::string>(key);
  fs::path p(given);
  if (p.is_relative()) p = base_dir / p;
  if (!fs::exists(p))
    throw InputError(
        fmt::format("{}: {} '{}': no such file {}", where(key), role, full_key(key), p.string()));
  const InputFile& in = owner_->record_input(role, p);
  const std::string hash_key = std::string(key) + "_sha256";
  if (const auto want = find<std::string>(hash_key)) {
    if (*want != in.sha256)
      throw InputError(fmt::format(
          "{}: {} {} has sha256 {}, but '{}' = \"{}\": the file changed since this case was "
          "resolved, so the run would not reproduce it (restore the file, or remove the hash to "
          "accept the new data)",
          where(hash_key), role, in.path.string(), in.sha256, full_key(hash_key), *want));
  } else {
    owner_->set_value(full_key(hash_key), toml::value<std::string>(in.sha256),
                      "content hash, checked when the case is run");
  }
  if (in.path.string() != given)
    owner_->set_value(full_key(key), toml::value<std::string>(in.path.string()),
                      fmt::format("absolute path (given: {})", given));
  return in.path;
}

bool CaseTable::has(std::string_view key) const { return node(key) != nullptr; }

double CaseTable::number(std::string_view key, std::string_view expected) const {
  const toml::node* n = node(key);
  if (!n)
    throw InputError(
        fmt::format("{}: missing key '{}' (expected {})", where(), full_key(key), expected));
  mark(key);
  if (auto v = n->value<double>()) return *v;
  throw InputError(fmt::format("{}: key '{}' must be {}", where(key), full_key(key), expected));
}

// Optional keys are recorded even when absent, so a typo can be matched to them.
double CaseTable::number_or(std::string_view key, double fallback) const {
  mark(key);
  if (!has(key)) apply_default(key, toml::value<double>(fallback));
  return number(key);
}

double CaseTable::integer_or(std::string_view key, std::int64_t fallback) const {
  mark(key);
  if (!has(key)) apply_default(key, toml::value<std::int64_t>(fallback));
  return number(key);
}

std::string CaseTable::string(std::string_view key, std::string_view expected) const {
  const toml::node* n = node(key);
  if (!n)
    throw InputError(
        fmt::format("{}: missing key '{}' (expected {})", where(), full_key(key), expected));
  mark(key);
  if (auto v = n->value<std::string>()) return *v;
  throw InputError(fmt::format("{}: key '{}' must be {}", where(key), full_key(key), expected));
}

std::string CaseTable::string_or(std::string_view key, std::string_view fallback) const {
  mark(key);
  if (!has(key)) apply_default(key, toml::value<std::string>(std::string(fallback)));
  return string(key);
}

bool CaseTable::boolean_or(std::string_view key, bool fallback) const {
  mark(key);
  if (!has(key)) apply_default(key, toml::value<bool>(fallback));
  if (auto v = node(key)->value<bool>()) return *v;
  throw InputError(fmt::format("{}: key '{}' must be true or false", where(key), full_key(key)));
}

std::vector<double> CaseTable::numbers(std::string_view key, std::string_view expected) const {
  const toml::node* n = node(key);
  if (!n)
    throw InputError(
        fmt::format("{}: missing key '{}' (expected {})", where(), full_key(key), expected));
  mark(key);
  const auto* arr = n->as_array();
  if (!arr)
    throw InputError(fmt::format("{}: key '{}' must be {}", where(key), full_key(key), expected));
  std::vector<double> out;
  for (const auto& e : *arr) {
    auto v = e.value<double>();
    if (!v)
      throw InputError(fmt::format("{}: key '{}' must be {}", where(key), full_key(key), expected));
    out.push_back(*v);
  }
  return out;
}

CaseTable CaseTable::table(std::string_view key) const {
  toml::node* n = table_->get(key);
  if (!n) throw InputError(fmt::format("{}: missing table [{}]", where(), full_key(key)));
  auto* t = n->as_table();
  if (!t) throw InputError(fmt::format("{}: '{}' must be a table", where(key), full_key(key)));
  return CaseTable(t, full_key(key), owner_);
}

std::optional<CaseTable> CaseTable::optional_table(std::string_view key) const {
  mark(key);
  if (!has(key)) return std::nullopt;
  return table(key);
}

std::vector<CaseTable> CaseTable::tables(std::string_view key) const {
  toml::node* n = table_->get(key);
  if (!n)
    throw InputError(fmt::format("{}: missing array of tables [[{}]]", where(), full_key(key)));
  auto* arr = n->as_array();
  if (!arr || !arr->is_array_of_tables())
    throw InputError(fmt::format("{}: '{}' must be an array of tables", where(key), full_key(key)));
  std::vector<CaseTable> out;
  for (std::size_t i = 0; i < arr->size(); ++i)
    out.push_back(
        CaseTable(arr->get(i)->as_table(), fmt::format("{}[{}]", full_key(key), i), owner_));
  return out;
}

// --- reading through the key table -------------------------------------------------------------

namespace {

template <typename T>
bool fits(KeyKind k) {
  if constexpr (std::is_same_v<T, double>) return k == KeyKind::kNumber;
  if constexpr (std::is_same_v<T, int> || std::is_same_v<T, std::int64_t>)
    return k == KeyKind::kInteger;
  if constexpr (std::is_same_v<T, bool>) return k == KeyKind::kBoolean;
  if constexpr (std::is_same_v<T, std::string>)
    return k == KeyKind::kString || k == KeyKind::kChoice || k == KeyKind::kPath;
  if constexpr (std::is_same_v<T, std::vector<double>>)
    return k == KeyKind::kNumberArray || k == KeyKind::kNumberOrArray;
  if constexpr (std::is_same_v<T, std::vector<int>>) return k == KeyKind::kIntegerArray;
  return false;
}

toml::value<double> default_node(double v) { return toml::value<double>(v); }
toml::value<std::int64_t> default_node(int v) { return toml::value<std::int64_t>(v); }
toml::value<std::int64_t> default_node(std::int64_t v) { return toml::value<std::int64_t>(v); }
toml::value<bool> default_node(bool v) { return toml::value<bool>(v); }
toml::value<std::string> default_node(const std::string& v) { return toml::value<std::string>(v); }

// " m/s" after a range, nothing for dimensionless numbers.
std::string unit_suffix(const CaseKey& s) {
  return s.unit.empty() || s.unit == "1" ? "" : fmt::format(" {}", s.unit);
}

}  // namespace

const CaseKey& CaseTable::spec(std::string_view key) const {
  return case_key(owner_->table_key(full_key(key)));
}

template <typename T>
const CaseKey& CaseTable::typed_spec(std::string_view key) const {
  const CaseKey& s = spec(key);
  if (!fits<T>(s.kind))
    throw std::logic_error(fmt::format("railflex: case key '{}' is not read as its kind ({})",
                                       s.key, expected_form(s)));
  return s;
}

template <typename T>
T CaseTable::convert(std::string_view key, const CaseKey& s) const {
  const toml::node& n = *node(key);
  const auto bad = [&](const toml::node& v, const std::string& index = {}) {
    return InputError(fmt::format("{}: {}{} must be {} ({}), got {}", where(key), full_key(key),
                                  index, expected_form(s), s.description, toml_value_text(v)));
  };
  const auto check_range = [&](double v, const std::string& index = {}) {
    if (s.range.contains(v)) return;
    const bool negative = s.range.lo == 0.0 && !s.range.lo_open && v < 0.0;
    throw InputError(fmt::format("{}: {}{} must be {}{}, got {} ({}{})", where(key), full_key(key),
                                 index, s.range.text(), unit_suffix(s), v, s.description,
                                 negative ? "; a negative value is not physical" : ""));
  };
  // A finite number in range; for integers an integral one that fits an int if T holds ints.
  constexpr bool ints = std::is_same_v<T, int> || std::is_same_v<T, std::vector<int>>;
  const auto number = [&](const toml::node& v, bool integer, const std::string& index = {}) {
    const auto x = v.value<double>();
    if (!x || !std::isfinite(*x) || v.is_boolean()) throw bad(v, index);
    if (integer && *x != std::floor(*x)) throw bad(v, index);
    check_range(*x, index);
    if (integer && ints &&
        !(*x >= std::numeric_limits<int>::min() && *x <= std::numeric_limits<int>::max()))
      throw InputError(fmt::format("{}: {}{} = {} is too large an integer ({})", where(key),
                                   full_key(key), index, *x, s.description));
    return *x;
  };
  if constexpr (std::is_same_v<T, double>) {
    return number(n, false);
  } else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, std::int64_t>) {
    // Exact for 64-bit integers (a seed); through double otherwise.
    if (auto i = n.value_exact<std::int64_t>(); i && std::is_same_v<T, std::int64_t>) {
      check_range(static_cast<double>(*i));
      return static_cast<T>(*i);
    }
    return static_cast<T>(number(n, true));
  } else if constexpr (std::is_same_v<T, bool>) {
    if (auto b = n.value_exact<bool>()) return *b;
    throw bad(n);
  } else if constexpr (std::is_same_v<T, std::string>) {
    auto v = n.value_exact<std::string>();
    if (!v) throw bad(n);
    if (s.kind == KeyKind::kChoice &&
        std::find(s.choices.begin(), s.choices.end(), *v) == s.choices.end())
      throw InputError(fmt::format("{}: {} = \"{}\": unknown {}, expected one of {} ({})",
                                   where(key), full_key(key), *v, s.noun,
                                   fmt::join(s.choices, ", "), s.description));
    return *v;
  } else {
    constexpr bool integers = std::is_same_v<T, std::vector<int>>;
    T out;
    const auto* arr = n.as_array();
    if (!arr) {
      if (s.kind != KeyKind::kNumberOrArray) throw bad(n);
      out.push_back(static_cast<typename T::value_type>(number(n, integers)));
      return out;
    }
    for (std::size_t i = 0; i < arr->size(); ++i)
      out.push_back(static_cast<typename T::value_type>(
          number(*arr->get(i), integers, fmt::format("[{}]", i))));
    return out;
  }
}

template <typename T>
T CaseTable::get(std::string_view key) const {
  const CaseKey& s = typed_spec<T>(key);
  mark(key);
  if (!has(key)) {
    if (s.presence != Presence::kDefault)
      throw InputError(fmt::format("{}: missing key '{}' (expected {}: {})", where(), full_key(key),
                                   expected_form(s), s.description));
    std::visit(
        [&](const auto& d) {
          if constexpr (!std::is_same_v<std::decay_t<decltype(d)>, std::monostate>)
            apply_default(key, default_node(d));
        },
        s.default_value);
  }
  return convert<T>(key, s);
}

template <typename T>
T CaseTable::get(std::string_view key, const T& derived) const {
  const CaseKey& s = typed_spec<T>(key);
  if (s.presence != Presence::kDerived)
    throw std::logic_error(fmt::format(
        "railflex: case key '{}' has no derived default in the key table (io/case_keys.cpp)",
        s.key));
  mark(key);
  if (!has(key)) apply_default(key, default_node(derived));
  return convert<T>(key, s);
}

template <typename T>
std::optional<T> CaseTable::find(std::string_view key) const {
  const CaseKey& s = typed_spec<T>(key);
  mark(key);
  if (!has(key)) return std::nullopt;
  return convert<T>(key, s);
}

template double CaseTable::get<double>(std::string_view) const;
template int CaseTable::get<int>(std::string_view) const;
template std::int64_t CaseTable::get<std::int64_t>(std::string_view) const;
template bool CaseTable::get<bool>(std::string_view) const;
template std::string CaseTable::get<std::string>(std::string_view) const;
template std::vector<double> CaseTable::get<std::vector<double>>(std::string_view) const;
template std::vector<int> CaseTable::get<std::vector<int>>(std::string_view) const;
template double CaseTable::get<double>(std::string_view, const double&) const;
template int CaseTable::get<int>(std::string_view, const int&) const;
template std::string CaseTable::get<std::string>(std::string_view, const std::string&) const;
template std::optional<double> CaseTable::find<double>(std::string_view) const;
template std::optional<int> CaseTable::find<int>(std::string_view) const;
template std::optional<bool> CaseTable::find<bool>(std::string_view) const;
template std::optional<std::string> CaseTable::find<std::string>(std::string_view) const;
template std::optional<std::vector<double>> CaseTable::find<std::vector<double>>(
    std::string_view) const;
template std::optional<std::vector<int>> CaseTable::find<std::vector<int>>(std::string_view) const;

// --- CaseFile ---------------------------------------------------------------------------------

std::string CaseFile::table_key(std::string_view full_key) const {
  std::string out = key_prefix_;
  std::size_t i = 0;
  while (i < full_key.size()) {
    std::size_t j = i;
    while (j < full_key.size() && full_key[j] != '.' && full_key[j] != '[') ++j;
    const CaseKey* parent = out.empty() ? nullptr : find_case_key(out);
    const bool named = parent && parent->kind == KeyKind::kTableMap;
    if (!out.empty()) out += '.';
    out += named ? std::string_view("<name>") : full_key.substr(i, j - i);
    i = j;
    while (i < full_key.size() && full_key[i] == '[') {
      const std::size_t close = full_key.find(']', i);
      out += "[]";
      i = close == std::string_view::npos ? full_key.size() : close + 1;
    }
    if (i < full_key.size() && full_key[i] == '.') ++i;
  }
  return out;
}

std::set<std::string> CaseFile::keys_read() const {
  std::set<std::string> out;
  for (const auto& k : used_) {
    std::string s = table_key(k);
    while (!s.empty()) {
      if (s.size() >= 2 && s.compare(s.size() - 2, 2, "[]") == 0) s.resize(s.size() - 2);
      out.insert(s);
      const std::size_t cut = s.find_last_of('.');
      if (cut == std::string::npos) break;
      s.resize(cut);
    }
  }
  return out;
}

std::string CaseFile::where_of(const std::string& full_key, const toml::node* n) const {
  // Text from a file (this one, or a preset merged in) knows its file and line.
  if (n && n->source().begin.line > 0) {
    const auto& p = n->source().path;
    return fmt::format("{}:{}", p ? *p : path_.string(), n->source().begin.line);
  }
  // Else the origin of the key or of the closest enclosing key.
  std::string k = full_key;
  while (!k.empty()) {
    if (const auto it = origin_.find(k); it != origin_.end()) return it->second.where;
    const auto cut = k.find_last_of(".[");
    if (cut == std::string::npos) break;
    k.resize(cut);
  }
  return path_.string();
}

CaseFile CaseFile::load(const std::filesystem::path& path) {
  check_input_file(path, "a TOML file (a run case or a preset)", kMaxTomlBytes);
  try {
    CaseFile f;
    f.table_ = toml::parse_file(path.string());
    f.path_ = path;
    return f;
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}: TOML syntax error: {}", path.string(),
                                 e.source().begin.line, e.description()));
  }
}

CaseFile CaseFile::parse(std::string_view text, const std::filesystem::path& name) {
  try {
    CaseFile f;
    f.table_ = toml::parse(text, name.string());
    f.path_ = name;
    return f;
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}: TOML syntax error: {}", name.string(),
                                 e.source().begin.line, e.description()));
  }
}

void CaseFile::apply_overrides(const std::vector<std::string>& assignments) {
  for (const auto& a : assignments) {
    const auto eq = a.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError(fmt::format("--set '{}': expected key=value, e.g. track.pad.kz=6.5e7", a));
    const std::string key = a.substr(0, eq);
    const std::string value = a.substr(eq + 1);
    const std::string what = fmt::format("--set '{}'", a);
    const auto parts = split_key(key, what);
    // An element of an array that a preset brings: applied when the preset is merged.
    if (indexes_missing_array(&table_, parts)) {
      pending_.push_back(a);
      continue;
    }
    toml::table* t = walk_tables(&table_, parts, parts.size() - 1, what);
    toml::table parsed;
    try {
      parsed = toml::parse("v = " + value);
    } catch (const toml::parse_error&) {
      parsed.insert_or_assign("v", value);  // not a TOML value: taken as a string
    }
    toml::node& v = *parsed.get("v");
    const KeyPart& leaf = parts.back();
    // Values are copied, which drops the source position of the parsed "v = ..." text: where()
    // then names the --set option.
    if (leaf.index.empty()) {
      v.visit([&](const auto& x) { t->insert_or_assign(leaf.name, x); });
    } else {
      KeyPart array_part = leaf;
      const std::size_t k = array_part.index.back();
      array_part.index.pop_back();
      toml::node* n = t->get(leaf.name);
      if (!n) throw InputError(fmt::format("{}: there is no array '{}' to index", what, leaf.name));
      auto* arr = follow_index(n, array_part, what)->as_array();
      if (!arr)
        throw InputError(fmt::format("{}: '{}' is not an array, it cannot be indexed", what,
                                     key.substr(0, key.rfind('['))));
      follow_index(n, leaf, what);  // range check with the full message
      v.visit(
          [&](const auto& x) { arr->replace(arr->begin() + static_cast<std::ptrdiff_t>(k), x); });
    }
    origin_[key] = {what, "--set"};
    if (!leaf.index.empty()) origin_.emplace(key.substr(0, key.rfind('[')), Origin{what, "--set"});
  }
}

void CaseFile::check_all_used() const {
  if (!pending_.empty()) {
    const std::string& a = pending_.front();
    const auto parts = split_key(a.substr(0, a.find('=')), a);
    for (const auto& p : parts)
      if (!p.index.empty())
        throw InputError(fmt::format(
            "--set '{}': there is no array '{}' to index (neither in the case nor in its "
            "presets)",
            a, p.name));
  }
  std::vector<std::pair<std::string, const toml::node*>> leaves;
  collect_leaves(table_, "", leaves);
  std::vector<std::string> problems;
  for (const auto& [key, node] : leaves) {
    // A key read as a whole (an array of numbers) covers its elements.
    if (used_.count(key) || used_.count(key.substr(0, key.find('[')))) continue;
    std::string hint;
    std::size_t best = 3;
    for (const auto& u : used_) {
      const std::size_t d = edit_distance(key, u);
      if (d < best) best = d, hint = fmt::format(" (did you mean '{}'?)", u);
    }
    problems.push_back(fmt::format("{}: unknown key '{}'{}", where_of(key, node), key, hint));
  }
  if (problems.empty()) return;
  std::string msg;
  for (const auto& p : problems) msg += (msg.empty() ? "" : "\n") + p;
  throw InputError(msg);
}

namespace {
void merge_tables(toml::table& into, toml::table& from) {
  for (auto& [k, v] : from) {
    const std::string key(k.str());  // a named copy: clang 14 cannot capture a binding
    toml::node* mine = into.get(key);
    if (!mine) {
      v.visit([&](auto&& x) { into.insert_or_assign(key, std::move(x)); });
    } else if (mine->is_table() && v.is_table()) {
      merge_tables(*mine->as_table(), *v.as_table());
    }  // else the case's own value wins
  }
}
}  // namespace

void CaseFile::merge(std::string_view into_key, CaseFile&& preset, std::string_view from_key,
                     const std::string& note) {
  toml::table* from = &preset.table_;
  if (!from_key.empty()) {
    const auto parts = split_key(from_key, preset.path_.string());
    for (const auto& p : parts) {
      toml::node* n = from->get(p.name);
      from = n ? n->as_table() : nullptr;
      if (!from)
        throw InputError(fmt::format("{}: no [{}] table", preset.path_.string(), from_key));
    }
  }
  toml::table* into = ensure_table(into_key).table_;
  merge_tables(*into, *from);
  // Overrides of array elements that waited for this preset.
  std::vector<std::string> waiting;
  waiting.swap(pending_);
  apply_overrides(waiting);
  if (!note.empty()) annotate(into_key, note);
  // The preset's own overrides and defaults keep their origin under the new key.
  for (auto& [k, o] : preset.origin_) {
    std::string rest;
    if (from_key.empty())
      rest = "." + k;
    else if (k.size() > from_key.size() && k.compare(0, from_key.size(), from_key) == 0 &&
             (k[from_key.size()] == '.' || k[from_key.size()] == '['))
      rest = k.substr(from_key.size());
    else
      continue;
    origin_.emplace(
        into_key.empty() ? rest.substr(rest[0] == '.' ? 1 : 0) : std::string(into_key) + rest, o);
  }
  for (auto& in : preset.inputs_) inputs_.push_back(std::move(in));
}

void CaseFile::erase(std::string_view key) {
  const auto parts = split_key(key, path_.string());
  toml::table* t = &table_;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    toml::node* n = t->get(parts[i].name);
    t = n ? n->as_table() : nullptr;
    if (!t) return;
  }
  t->erase(parts.back().name);
  origin_.erase(std::string(key));
}

void CaseFile::set_value(std::string_view key, toml::node&& value, const std::string& note) {
  const auto parts = split_key(key, path_.string());
  toml::table* t = walk_tables(&table_, parts, parts.size() - 1, path_.string());
  value.visit([&](auto&& x) { t->insert_or_assign(parts.back().name, std::move(x)); });
  origin_[std::string(key)] = {fmt::format("{} ('{}': {})", path_.string(), key, note), note};
  used_.insert(std::string(key));
}

CaseTable CaseFile::ensure_table(std::string_view key) {
  if (key.empty()) return root();
  const auto parts = split_key(key, path_.string());
  return CaseTable(walk_tables(&table_, parts, parts.size(), path_.string()), std::string(key),
                   this);
}

void CaseFile::annotate(std::string_view table_key, const std::string& note) {
  auto& v = notes_[std::string(table_key)];
  std::istringstream lines(note);
  for (std::string line; std::getline(lines, line);) v.push_back(line);
}

const InputFile& CaseFile::record_input(const std::string& role,
                                        const std::filesystem::path& path) {
  const auto abs = std::filesystem::weakly_canonical(std::filesystem::absolute(path));
  inputs_.push_back({role, abs, sha256_file(abs)});
  return inputs_.back();
}

std::string CaseFile::resolved_text(const std::string& header,
                                    const std::vector<std::string>& root_order) const {
  std::map<std::string, std::string> leaf_notes;
  for (const auto& [k, o] : origin_) leaf_notes[k] = o.note;
  return toml_text(table_, leaf_notes, notes_, header, root_order);
}

}  // namespace railflex::io
