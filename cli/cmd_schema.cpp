// `railflex schema [--kind KIND]`: the JSON Schema of the case format (or of a part file) from
// the key table (io/case_schema.hpp), for editors that complete and check TOML (docs/library.md).

#include <fmt/format.h>

#include <memory>

#include "cli/command.hpp"
#include "io/case_schema.hpp"

namespace {

const bool registered = railflex::cli::register_command(
    "schema", "Print the JSON Schema of case files (every key, type, unit, default, range)",
    [](CLI::App& app) -> railflex::cli::Runner {
      auto kind = std::make_shared<std::string>("case");
      app.add_option("--kind", *kind,
                     "case, or a part file: vehicle, irregularity, track, rail, wheelset")
          ->capture_default_str();
      return [kind] {
        fmt::print("{}", railflex::io::case_schema_json(*kind));
        return 0;
      };
    });

}  // namespace
