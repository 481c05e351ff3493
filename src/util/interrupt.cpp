#include "util/interrupt.h"

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstring>

namespace pba {

namespace {

std::atomic<int> g_signal{0};
std::atomic<bool> g_deferred{false};
std::atomic<const char*> g_note{nullptr};  // said when a first signal is deferred

// Fixed slots, so the handlers touch no allocator: `ready` is set once the path is complete.
constexpr int kSlots = 64;
constexpr std::size_t kMaxPath = 4096;
struct Slot {
  std::atomic<bool> used{false};
  std::atomic<bool> ready{false};
  char path[kMaxPath];
};
Slot g_slots[kSlots];

void remove_tracked() {
  for (Slot& s : g_slots)
    if (s.ready.load()) ::unlink(s.path);
}

void say(const char* text) {
  const ssize_t ignored = ::write(STDERR_FILENO, text, std::strlen(text));
  (void)ignored;
}

extern "C" void on_signal(int sig) {
  const bool again = g_signal.exchange(sig) != 0;
  if (!again && g_deferred.load()) {
    if (const char* note = g_note.load()) say(note);
    return;
  }
  remove_tracked();
  say(again ? "pba: interrupted again; stopped at once, temporary files removed\n"
            : "pba: interrupted; no output was left under the requested names\n");
  ::_exit(128 + sig);
}

// abort() (llvmpipe's "LLVM ERROR: Unable to allocate section memory") and crashes in a library
// that ran out of address space: an internal failure, exit 1, with no temporary file left.
extern "C" void on_fatal(int sig) {
  remove_tracked();
  say(sig == SIGABRT ? "pba: internal error: a library aborted the process"
                     : "pba: internal error: the process crashed (SIGSEGV or SIGBUS)");
  say(" (see above; often out of memory or address space, e.g. under RLIMIT_AS); no output was "
      "left under the requested names\n");
  ::_exit(1);
}

// The sanitizers report these signals themselves.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

}  // namespace

void install_interrupt_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  if (!kSanitized) {
    sa.sa_handler = on_fatal;
    for (const int sig : {SIGABRT, SIGSEGV, SIGBUS}) sigaction(sig, &sa, nullptr);
  }
  std::signal(SIGXFSZ, SIG_IGN);
  // The launcher (src/launcher/launcher.c) blocked them until now: one that arrived while the
  // libraries were loaded is delivered here, to the handler.
  sigset_t blocked;
  sigemptyset(&blocked);
  sigaddset(&blocked, SIGINT);
  sigaddset(&blocked, SIGTERM);
  sigprocmask(SIG_UNBLOCK, &blocked, nullptr);
}

void defer_interrupts(const char* note) {
  if (note) g_note.store(note);
  g_deferred.store(true);
}

int interrupt_signal() {
  return g_signal.load();
}

void reset_interrupt() {
  g_signal.store(0);
  g_deferred.store(false);
  g_note.store(nullptr);
}

void throw_if_interrupted() {
  if (const int sig = interrupt_signal()) throw Interrupted(sig);
}

int track_temporary(const std::string& path) {
  if (path.size() >= kMaxPath) return -1;
  for (int i = 0; i < kSlots; ++i) {
    bool expected = false;
    if (!g_slots[i].used.compare_exchange_strong(expected, true)) continue;
    std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
    g_slots[i].ready.store(true);
    return i;
  }
  return -1;
}

void untrack_temporary(int slot) {
  if (slot < 0 || slot >= kSlots) return;
  g_slots[slot].ready.store(false);
  g_slots[slot].used.store(false);
}

}  // namespace pba
