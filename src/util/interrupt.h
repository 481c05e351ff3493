// Signals. SIGINT / SIGTERM end the process at once while nothing has been written (loading
// meshes, building the scene, `validate`); once a command starts writing outputs it calls
// defer_interrupts() and a signal only sets a flag the stages poll, so every stage stops cleanly.
// A second signal always ends the process at once. Whenever the process ends from a handler
// (also SIGABRT, exit 1, e.g. llvmpipe's "LLVM ERROR: Unable to allocate section memory"), the
// temporary files registered with track_temporary() are removed first, so no partial output
// survives. SIGSEGV and SIGBUS (a library that ran out of address space) end it with exit 1 the
// same way (not in sanitizer builds, which report them).
#pragma once

#include <stdexcept>
#include <string>

namespace pba {

// Installs the handlers and ignores SIGXFSZ, so a write beyond RLIMIT_FSIZE fails with EFBIG and
// is reported like a full disk (idempotent; main calls it first thing). Then unblocks SIGINT and
// SIGTERM, which the launcher blocks while the libraries load (src/launcher/launcher.c).
void install_interrupt_handlers();
// From now on a first SIGINT / SIGTERM only sets the flag, and writes `note` (a string literal)
// to stderr if given.
void defer_interrupts(const char* note = nullptr);
// The signal number received, or 0.
int interrupt_signal();
// For tests: clears the flag and goes back to ending at once.
void reset_interrupt();

// Registers a temporary file for the handlers to remove; returns a slot for untrack_temporary,
// or -1 when all slots are taken (the file is then only removed by its owner).
int track_temporary(const std::string& path);
void untrack_temporary(int slot);

// Thrown by a stage that noticed SIGINT/SIGTERM; `left` says what output remains, if any, and
// `at` where the run stopped ("at t = 0.43 s of the simulation"), if known.
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int sig, std::string what_is_left = "", std::string where = "")
      : std::runtime_error("interrupted by signal"),
        signal(sig),
        left(std::move(what_is_left)),
        at(std::move(where)) {}
  int signal;
  std::string left, at;
};

// Throws Interrupted if a signal arrived.
void throw_if_interrupted();

}  // namespace pba
