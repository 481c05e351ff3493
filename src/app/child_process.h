// Runs pba itself as child processes: a sweep's variants and a clip's pieces, a few at a time.
// Each child reads /dev/null and writes its stdout and stderr into its own log file, so one
// that fails or crashes costs only its own result.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace pba {

struct ChildTask {
  std::vector<std::string> argv;  // argv[0] is the program (a path)
  std::string log;                // stdout and stderr go here (truncated first)
  // Called in the parent when the child has ended: its exit code, or 128 + signal.
  std::function<void(int exit_code)> done;
};

// Runs every task, at most `jobs` at once, in order. On SIGINT / SIGTERM (util/interrupt.h,
// after defer_interrupts) the running children get SIGTERM, are waited for, and Interrupted is
// thrown. InternalError when a child cannot be started.
void run_children(std::vector<ChildTask>& tasks, int jobs);

// The executable to start pba again with: the launcher `pba` beside the running pba-core, or
// the running executable itself (/proc/self/exe).
std::string self_executable();

// Runs `argv` to the end and returns its stdout; InputError naming the program when it cannot be
// started (not on PATH), InternalError with its output when it exits non-zero.
std::string run_and_capture(const std::vector<std::string>& argv);

}  // namespace pba
