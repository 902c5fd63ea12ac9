#include "stop_signals.hpp"

#include <unistd.h>

#include <cstring>

#include "commands.hpp"

namespace biped::cli {

namespace {
std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
const char* g_message = "";

extern "C" void on_stop_signal(int sig) {
  if (g_signal.exchange(sig) != 0) ::_exit(128 + sig);
  g_stop.store(true);
  const ssize_t ignored = ::write(2, g_message, std::strlen(g_message));
  (void)ignored;
}
}  // namespace

StopOnSignals::StopOnSignals(const char* message) {
  g_stop = false;
  g_signal = 0;
  g_message = message;
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &sa, &old_int_);
  ::sigaction(SIGTERM, &sa, &old_term_);
}

StopOnSignals::~StopOnSignals() {
  ::sigaction(SIGINT, &old_int_, nullptr);
  ::sigaction(SIGTERM, &old_term_, nullptr);
}

const std::atomic<bool>& StopOnSignals::token() { return g_stop; }

int StopOnSignals::exit_code() const {
  const int s = g_signal.load();
  return s == SIGINT ? kExitInterrupted : s == SIGTERM ? kExitTerminated : s ? 128 + s : 0;
}

}  // namespace biped::cli
