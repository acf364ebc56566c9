#include "study/signals.hpp"
#include "core/layers.hpp"

#include <signal.h>
#include <unistd.h>

#include "core/error.hpp"

namespace needlesteer::study {
namespace {

// The CLI's exit code for an interrupted run (cli/exit_codes.hpp kInterrupted: 128 + SIGINT).
constexpr int kInterruptedExit = 130;

// Signal handlers can only reach globals; both are lock-free atomics.
std::atomic<StopFlag*> g_flag{nullptr};
std::atomic<int> g_signals{0};
struct sigaction g_old_int, g_old_term;

void write_stderr(const char* s) {
  size_t n = 0;
  while (s[n]) ++n;
  [[maybe_unused]] const ssize_t w = write(STDERR_FILENO, s, n);
}

extern "C" void on_stop_signal(int) {
  if (g_signals.fetch_add(1) > 0) {
    write_stderr("\nneedlesteer: second signal, exiting now (finished trials are kept)\n");
    _exit(kInterruptedExit);
  }
  if (StopFlag* f = g_flag.load()) f->store(true);
  write_stderr("\nneedlesteer: stopping: no new trials, running ones end as interrupted (again to exit now)\n");
}

}  // namespace

StopSignals::StopSignals(StopFlag& flag) {
  StopFlag* expected = nullptr;
  NS_CHECK(g_flag.compare_exchange_strong(expected, &flag), "StopSignals: already installed");
  g_signals.store(0);
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, &g_old_int);
  sigaction(SIGTERM, &sa, &g_old_term);
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &g_old_int, nullptr);
  sigaction(SIGTERM, &g_old_term, nullptr);
  g_flag.store(nullptr);
}

}  // namespace needlesteer::study
