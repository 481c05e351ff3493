#include "pipeline/interrupt.h"

#include <atomic>
#include <csignal>

namespace pba {

namespace {
std::atomic<int> g_signal{0};
extern "C" void on_signal(int sig) {
  g_signal.store(sig);
}
}  // namespace

void install_interrupt_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int interrupt_signal() {
  return g_signal.load();
}
void reset_interrupt() {
  g_signal.store(0);
}

}  // namespace pba
