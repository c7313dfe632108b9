#pragma once
// TOML case and part files with named, addressable parameters.
//
// Every value is reached by a dotted key ("track.pad.kz", array elements "wheelset.modes[1]",
// "wheelset.fe.axle.segments[2].radius"). `--set key=value` overrides are applied before reading.
// Every key the code reads is recorded, so a key that nobody reads (a typo) is reported with its
// file and line. Presets (part files) are merged into a case's tables (merge()); a default the
// reader applies is written into the table (get() / number_or() etc.), so resolved_text() is the
// complete, self-contained case that was run (docs/run.md, "Resolved case").
//
// Case files read their keys through the key table (io/case_keys.hpp) with get() and find():
// kind, default, range and the error message of every key come from there. The untyped
// accessors (number(), number_or(), ...) serve other TOML files (sweep definitions, geometry
// presets).

#include <toml++/toml.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "io/input_file.hpp"

namespace railflex::io {

// Levenshtein distance (for "did you mean" hints).
std::size_t edit_distance(std::string_view a, std::string_view b);

class CaseFile;
struct CaseKey;

// A view of one table of a case file. Reading a key marks it as used.
class CaseTable {
 public:
  // Through the key table (io/case_keys.hpp). T: double (kind number), int or std::int64_t
  // (integer), bool (boolean), std::string (string, choice, path), std::vector<double> (number
  // array, number or array), std::vector<int> (integer array). A value of the wrong type, out of
  // range or not among the choices throws InputError naming the file and line, the key, the
  // expected form with its unit and range, and the key's description; so does a missing key
  // without a default. A key absent from the table, a T that does not fit its kind, or a derived
  // default for a key whose table entry is not Presence::kDerived, throws std::logic_error.
  //
  // The value; when absent, the table's default (written into the resolved case) or, for a key
  // without one, InputError (the key is required here).
  template <typename T>
  T get(std::string_view key) const;
  // A key whose default the reader derives from other keys (Presence::kDerived): `derived` is
  // written into the resolved case when the key is absent.
  template <typename T>
  T get(std::string_view key, const T& derived) const;
  // The value if given (checked), else nullopt; no default is applied.
  template <typename T>
  std::optional<T> find(std::string_view key) const;
  // The table entry of a key of this table.
  const CaseKey& spec(std::string_view key) const;

  // Required values: a missing or mistyped key throws InputError naming the
  // file, the full dotted key, and `expected` (e.g. "a stiffness in N/m").
  double number(std::string_view key, std::string_view expected = "a number") const;
  std::string string(std::string_view key, std::string_view expected = "a string") const;
  CaseTable table(std::string_view key) const;

  // Optional values: when absent, the fallback is written into the table as an applied default
  // (it appears in the resolved case, marked "# default").
  double number_or(std::string_view key, double fallback) const;
  double integer_or(std::string_view key, std::int64_t fallback) const;  // default as integer
  std::string string_or(std::string_view key, std::string_view fallback) const;
  bool boolean_or(std::string_view key, bool fallback) const;
  std::optional<CaseTable> optional_table(std::string_view key) const;
  std::vector<double> numbers(std::string_view key,
                              std::string_view expected = "an array of numbers") const;
  std::vector<CaseTable> tables(std::string_view key) const;  // array of tables
  // Marks an optional key as known without applying a default (read later, or only sometimes).
  void allow(std::string_view key) const;
  // A data file named by the string `key` (relative to base_dir unless absolute): checks that it
  // exists, writes the key back as an absolute path and `<key>_sha256` as its content hash; if
  // the case already gives `<key>_sha256`, a different hash is an InputError (the data changed).
  // Records the file as an input with `role`. Returns the absolute path.
  std::filesystem::path data_file(std::string_view key, const std::filesystem::path& base_dir,
                                  const std::string& role) const;

  bool has(std::string_view key) const;
  std::string full_key(std::string_view key) const;
  const toml::table& raw() const { return *table_; }
  const std::filesystem::path& file() const;
  CaseFile& owner() const { return *owner_; }
  // "file:line" of a key (or of this table when key is empty), for messages. A key merged from a
  // preset names the preset's file and line; one set by --set or applied as a default says so.
  std::string where(std::string_view key = {}) const;

 private:
  friend class CaseFile;
  CaseTable(toml::table* table, std::string prefix, CaseFile* owner)
      : table_(table), prefix_(std::move(prefix)), owner_(owner) {}
  const toml::node* node(std::string_view key) const;
  void mark(std::string_view key) const;
  void apply_default(std::string_view key, toml::node&& value) const;
  template <typename T>
  const CaseKey& typed_spec(std::string_view key) const;
  template <typename T>
  T convert(std::string_view key, const CaseKey& spec) const;

  toml::table* table_;
  std::string prefix_;
  CaseFile* owner_;
};

class CaseFile {
 public:
  // Parses path; a syntax error throws InputError with the file and line.
  static CaseFile load(const std::filesystem::path& path);
  static CaseFile parse(std::string_view text, const std::filesystem::path& name);

  // The case key of this file's root in the key table: "" for a run case or a vehicle file,
  // "track" for a track file, "wheelset.fe" for a wheelset file.
  void set_key_prefix(std::string prefix) { key_prefix_ = std::move(prefix); }
  // A key of this file ("track.pad.kz", "axle.segments[2].radius", "irregularity.irr1.type") in
  // the key table's notation ("track.pad.kz", "wheelset.fe.axle.segments[].radius",
  // "irregularity.<name>.type").
  std::string table_key(std::string_view full_key) const;
  // Every key a reader asked for (given or not) and the tables above them, in the key table's
  // notation.
  std::set<std::string> keys_read() const;

  // Applies "a.b.c=value" overrides (value parsed as TOML, else taken as a string). A part may
  // index an existing array: "a.b[2]=v" replaces element 2 (0-based), "a.t[1].k=v" sets key k of
  // the second table of an array of tables. Bad forms throw InputError.
  void apply_overrides(const std::vector<std::string>& assignments);

  CaseTable root() { return CaseTable(&table_, "", this); }
  // Throws InputError listing every key that was never read, with its line and,
  // where one is close, the known key it was probably meant to be.
  void check_all_used() const;

  // Merges the table `from_key` of `preset` ("" = its root) into this file's table `into_key`
  // (created if missing): every key the table lacks is moved in, recursively into sub-tables;
  // arrays count as values. Moved values keep their preset file and line for messages. `note`
  // is written as a comment above the table in resolved_text().
  void merge(std::string_view into_key, CaseFile&& preset, std::string_view from_key,
             const std::string& note);
  // Removes a key (e.g. a preset reference once it is expanded).
  void erase(std::string_view key);
  // Writes a value the reader derived (an absolute path, a hash, a preset value under another
  // name); `note` is its trailing comment in resolved_text().
  void set_value(std::string_view key, toml::node&& value, const std::string& note);
  // The table at a dotted key, created (empty) if missing.
  CaseTable ensure_table(std::string_view key);
  // Comment lines above a table's header in resolved_text().
  void annotate(std::string_view table_key, const std::string& note);
  // Records a file the case depends on (hashes it).
  const InputFile& record_input(const std::string& role, const std::filesystem::path& path);
  const std::vector<InputFile>& inputs() const { return inputs_; }

  // The case as resolved (file, overrides, merged presets, applied defaults) as TOML text:
  // `header` (comment lines), then the tables in a fixed order (root_order first, then the
  // others by name), each value with a trailing comment saying where it came from unless from
  // the case file itself.
  std::string resolved_text(const std::string& header = {},
                            const std::vector<std::string>& root_order = {}) const;
  const std::filesystem::path& path() const { return path_; }
  const toml::table& table() const { return table_; }

 private:
  friend class CaseTable;
  struct Origin {
    std::string where;  // for messages, e.g. "--set 'run.speed=60'"
    std::string note;   // trailing comment in resolved_text(), e.g. "--set"
  };
  std::string where_of(const std::string& full_key, const toml::node* n) const;

  toml::table table_;
  std::filesystem::path path_;
  std::string key_prefix_;
  std::set<std::string> used_;
  std::map<std::string, Origin> origin_;  // values not from this file's text, by full key
  // --set assignments of array elements not present yet (a preset brings the array).
  std::vector<std::string> pending_;
  std::map<std::string, std::vector<std::string>> notes_;  // table comments, by table key
  std::vector<InputFile> inputs_;
};

}  // namespace railflex::io
