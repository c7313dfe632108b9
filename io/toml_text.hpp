#pragma once
// TOML text of a case table with its provenance comments (CaseFile::resolved_text): keys quoted
// only where TOML needs it, strings escaped, doubles in the shortest form that reads back as
// the same value, a comment line list above a table's header and a trailing comment per value.

#include <toml++/toml.h>

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace railflex::io {

// A character of a TOML bare key (A-Z a-z 0-9 _ -).
bool toml_bare_key_char(char c);
// "prefix.key", or "key" for an empty prefix.
std::string join_key(const std::string& prefix, std::string_view key);
// One value as TOML text (inline tables and arrays included).
std::string toml_value_text(const toml::node& n);
// The whole table: `header` lines as comments first, then the root's leaves, its sub-tables in
// `root_order` (the others after them, in their order), arrays of tables as [[...]].
// leaf_notes: trailing comment by dotted key (array elements as key[i]); table_notes: comment
// lines above a table's header.
std::string toml_text(const toml::table& table,
                      const std::map<std::string, std::string>& leaf_notes,
                      const std::map<std::string, std::vector<std::string>>& table_notes,
                      const std::string& header, const std::vector<std::string>& root_order);

}  // namespace railflex::io
