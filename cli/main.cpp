// railflex: command-line entry point. Commands register themselves (command.hpp).

#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <map>

#include "cli/command.hpp"
#include "cli/interrupt.hpp"
#include "io/atomic_file.hpp"
#include "model/common/errors.hpp"

namespace railflex::cli {

std::vector<Command>& commands() {
  static std::vector<Command> registry;
  return registry;
}

bool register_command(std::string name, std::string description, Setup setup) {
  commands().push_back({std::move(name), std::move(description), std::move(setup)});
  return true;
}

}  // namespace railflex::cli

int main(int argc, char** argv) {
  using namespace railflex;
  CLI::App app{"railflex: vehicle-track coupled dynamics with flexible wheelsets"};
  app.set_version_flag("--version", std::string("railflex ") + RAILFLEX_VERSION);
  app.require_subcommand(1);

  auto& registry = cli::commands();
  std::sort(registry.begin(), registry.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  std::map<CLI::App*, cli::Runner> runners;
  try {
    for (auto& command : registry) {
      CLI::App* sub = app.add_subcommand(command.name, command.description);
      runners[sub] = command.setup(*sub);
    }
  } catch (const std::exception& e) {
    std::cerr << "railflex: internal error while setting up commands: " << e.what() << '\n';
    return 1;
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : cli::kExitBadInput;
  }

  // Exit codes: docs/exit-codes.md.
  try {
    for (auto& [sub, run] : runners)
      if (sub->parsed()) return run();
  } catch (const InputError& e) {
    std::cerr << "railflex: error: " << e.what() << '\n';
    return cli::kExitBadInput;
  } catch (const cli::Interrupted& e) {
    std::cerr << "railflex: " << e.what() << '\n';
    return cli::interrupt_exit_code();
  } catch (const io::OutputError& e) {
    std::cerr << "railflex: cannot write the output: " << e.what() << '\n';
    return cli::kExitOutput;
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << "railflex: cannot write the output: " << e.code().message();
    if (!e.path1().empty()) std::cerr << ": '" << e.path1().string() << "'";
    if (!e.path2().empty()) std::cerr << " -> '" << e.path2().string() << "'";
    std::cerr << '\n';
    return cli::kExitOutput;
  } catch (const std::bad_alloc&) {
    std::cerr << "railflex: failed: out of memory\n";
    return cli::kExitInternal;
  } catch (const std::exception& e) {
    std::cerr << "railflex: failed: " << e.what() << '\n';
    return cli::kExitInternal;
  }
  return 0;
}
