/* pba's launcher: blocks SIGINT and SIGTERM, then runs pba-core (the program itself) from its own
 * directory with the same arguments. pba-core maps about 150 libraries and runs their
 * initialisers before its main can install the signal handlers (about 0.2 s, more on a loaded
 * machine); a signal in that time would kill it with the default action, outside pba's exit
 * codes. Blocked here (a few hundred microseconds after exec), the signal stays pending across
 * exec until main has installed the handlers and unblocks it (util/interrupt.h): pba then ends
 * with its own message and 128 + signal. Plain C with libc only, so it starts at once. */
#include <errno.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

int main(int argc, char** argv) {
  (void)argc;
  sigset_t block;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  sigaddset(&block, SIGTERM);
  sigprocmask(SIG_BLOCK, &block, NULL);
  static const char core[] = "pba-core";
  char path[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", path, sizeof path - sizeof core);
  char* slash = n > 0 ? memrchr(path, '/', (size_t)n) : NULL;
  if (slash == NULL) {
    fprintf(stderr, "pba: internal error: cannot find the program's directory\n");
    return 1;
  }
  memcpy(slash + 1, core, sizeof core);
  execv(path, argv);
  fprintf(stderr, "pba: internal error: cannot run %s: %s\n", path, strerror(errno));
  return 1;
}
