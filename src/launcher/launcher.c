/* pba's launcher: blocks SIGINT and SIGTERM, then runs the program itself from its own directory
 * with the same arguments: pba-sim for the commands that need no renderer, video or figure
 * library (simulate, validate), pba-core for every other. pba-core maps about 150 libraries and
 * runs their initialisers before its main can install the signal handlers (about 0.2 s, more on
 * a loaded machine); a signal in that time would kill it with the default action, outside pba's
 * exit codes. Blocked here (a few hundred microseconds after exec), the signal stays pending
 * across exec until main has installed the handlers and unblocks it (util/interrupt.h): pba then
 * ends with its own message and 128 + signal. pba-sim maps none of libLLVM, OSMesa, FFmpeg or
 * cairo, which are most of pba-core's own memory (docs/design.md). Plain C with libc only, so it
 * starts at once.
 *
 * It also chooses how OpenMP's threads wait, which libgomp reads once when it loads, before any
 * main: on a machine whose cores are busy with other work it sets OMP_WAIT_POLICY=passive, so
 * that threads waiting at a barrier sleep instead of spinning on a core another thread needs
 * (two spinning threads on a busy 2-core machine ran a job 5-15x slower than one thread; passive,
 * as fast as one thread: docs/performance.md, "OpenMP wait policy"). On an idle machine, and
 * whenever the user set OMP_WAIT_POLICY or GOMP_SPINCOUNT, it leaves libgomp's default. */
#include <errno.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* The executable for the command word argv[1] (pba-core also runs these, and has the help). */
static const char* program(const char* command) {
  if (command != NULL && (strcmp(command, "simulate") == 0 || strcmp(command, "validate") == 0))
    return "pba-sim";
  return "pba-core";
}

/* The tasks running or ready to run other than this one, averaged over a few reads of
 * /proc/loadavg ("runnable/total" is its fourth field) 1 ms apart; 0 if it cannot be read. */
static double other_runnable(void) {
  enum { kReads = 5 };
  double sum = 0;
  for (int k = 0; k < kReads; ++k) {
    if (k > 0) usleep(1000);
    FILE* f = fopen("/proc/loadavg", "r");
    int runnable = 0;
    const int read = f != NULL ? fscanf(f, "%*f %*f %*f %d/", &runnable) : 0;
    if (f != NULL) fclose(f);
    if (read != 1) return 0;
    sum += runnable - 1;
  }
  return sum / kReads;
}

/* The OpenMP threads the command asks for: --threads N (or --threads=N), all cores for 0 or
 * none. */
static long requested_threads(int argc, char** argv, long cores) {
  long threads = 0;
  for (int k = 1; k < argc; ++k) {
    if (strcmp(argv[k], "--threads") == 0 && k + 1 < argc)
      threads = strtol(argv[k + 1], NULL, 10);
    else if (strncmp(argv[k], "--threads=", 10) == 0)
      threads = strtol(argv[k] + 10, NULL, 10);
  }
  return threads > 0 ? threads : cores;
}

/* Passive waiting when this run's threads and the other work need more cores than there are. */
static void choose_wait_policy(int argc, char** argv) {
  if (getenv("OMP_WAIT_POLICY") != NULL || getenv("GOMP_SPINCOUNT") != NULL) return;
  const long cores = sysconf(_SC_NPROCESSORS_ONLN);
  if (cores < 1) return;
  const long threads = requested_threads(argc, argv, cores);
  if (threads > 1 && (double)threads + other_runnable() > (double)cores + 0.5)
    setenv("OMP_WAIT_POLICY", "passive", 1);
}

int main(int argc, char** argv) {
  sigset_t block;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  sigaddset(&block, SIGTERM);
  sigprocmask(SIG_BLOCK, &block, NULL);
  choose_wait_policy(argc, argv);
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
