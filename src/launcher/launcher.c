/* pba's launcher: blocks SIGINT and SIGTERM, then runs the program itself from its own directory
 * with the same arguments: pba-sim for the commands that need no renderer, video or figure
 * library (simulate, validate), pba-core for every other. pba-core maps about 150 libraries and
 * runs their initialisers before its main can install the signal handlers (about 0.2 s, more on
 * a loaded machine); a signal in that time would kill it with the default action, outside pba's
 * exit codes. Blocked here (a few hundred microseconds after exec), the signal stays pending
 * across exec until main has installed the handlers and unblocks it (util/interrupt.h): pba then
 * ends with its own message and 128 + signal. pba-sim maps none of libLLVM, OSMesa, FFmpeg or
 * cairo, which are most of pba-core's own memory (docs/design.md). Plain C with libc only, so it
 * starts at once. */
#include <errno.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

/* The executable for the command word argv[1] (pba-core also runs these, and has the help). */
static const char* program(const char* command) {
  if (command != NULL && (strcmp(command, "simulate") == 0 || strcmp(command, "validate") == 0))
    return "pba-sim";
  return "pba-core";
}

int main(int argc, char** argv) {
  sigset_t block;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  sigaddset(&block, SIGTERM);
  sigprocmask(SIG_BLOCK, &block, NULL);
  const char* name = program(argc > 1 ? argv[1] : NULL);
  const size_t size = strlen(name) + 1;
  char path[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", path, sizeof path - size);
  char* slash = n > 0 ? memrchr(path, '/', (size_t)n) : NULL;
  if (slash == NULL) {
    fprintf(stderr, "pba: internal error: cannot find the program's directory\n");
    return 1;
  }
  memcpy(slash + 1, name, size);
  execv(path, argv);
  fprintf(stderr, "pba: internal error: cannot run %s: %s\n", path, strerror(errno));
  return 1;
}
