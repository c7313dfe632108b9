#include "cli/interrupt.hpp"

#include <signal.h>

#include <atomic>

namespace railflex::cli {
namespace {

volatile sig_atomic_t g_signal = 0;

extern "C" void on_signal(int s) {
  if (g_signal != 0) {
    // Second signal: the default action (terminate) at once.
    signal(s, SIG_DFL);
    raise(s);
    return;
  }
  g_signal = s;
}

}  // namespace

void install_interrupt_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int interrupt_signal() { return g_signal; }

int interrupt_exit_code() { return 128 + (g_signal != 0 ? static_cast<int>(g_signal) : SIGINT); }

std::function<int()> interrupt_poll() {
  return [] { return static_cast<int>(g_signal); };
}

}  // namespace railflex::cli
