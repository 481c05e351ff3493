// SIGINT / SIGTERM turn into a flag the pipeline polls, so every stage stops cleanly and no
// partial output survives under the requested name.
#pragma once

namespace pba {

// Installs the handlers (idempotent).
void install_interrupt_handlers();
// The signal number received, or 0.
int interrupt_signal();
// For tests.
void reset_interrupt();

}  // namespace pba

#include <stdexcept>

namespace pba {
// Thrown by a stage that noticed SIGINT/SIGTERM.
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int sig) : std::runtime_error("interrupted by signal"), signal(sig) {}
  int signal;
};
}  // namespace pba
