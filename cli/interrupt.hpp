#pragma once
// Exit codes of the railflex executable (docs/exit-codes.md) and the SIGINT/SIGTERM handling of
// the commands that can stop cleanly (run, compare): the first signal is recorded and the
// command stops at its next step; a second one ends the process at once (default action).

#include <functional>
#include <stdexcept>

namespace railflex::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;       // unexpected failure (a bug, out of memory)
inline constexpr int kExitBadInput = 2;       // bad case, file, option or output target
inline constexpr int kExitSolverFailure = 3;  // run: the integration failed (failure.json)
inline constexpr int kExitNotConverged = 4;   // identify: the fit did not converge
inline constexpr int kExitOutput = 5;         // an output could not be written (disk full, ...)
// Interrupted by signal s: 128 + s (130 SIGINT, 143 SIGTERM), as a shell reports it.

// Installs the handlers for SIGINT and SIGTERM (idempotent).
void install_interrupt_handlers();
// The signal received since install_interrupt_handlers(), or 0.
int interrupt_signal();
// 128 + the signal received (130 if none was).
int interrupt_exit_code();
// For run::DriverOptions::stop_requested and study::CompareSpec::stop_requested.
std::function<int()> interrupt_poll();

// Thrown by a command that stopped for a signal; main() exits with interrupt_exit_code().
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace railflex::cli
