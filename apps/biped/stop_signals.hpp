#pragma once
// SIGINT / SIGTERM as a stop token for the long commands (mc, tune): the
// handler only sets flags (async-signal-safe) and writes one line; the library
// sees the token and stops at a sample or evaluation boundary, so what is
// written is whole. A second signal exits at once (128 + signal).
#include <atomic>
#include <csignal>

namespace biped::cli {

class StopOnSignals {
 public:
  // `message`: what the first signal prints on stderr (a string literal: it must outlive the handler).
  explicit StopOnSignals(const char* message);
  ~StopOnSignals();
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;
  // The token: true once a signal came.
  static const std::atomic<bool>& token();
  static bool stopping() { return token().load(); }
  // 130 after SIGINT, 143 after SIGTERM, 0 without a signal.
  int exit_code() const;

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

}  // namespace biped::cli
