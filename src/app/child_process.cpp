#include "app/child_process.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <map>
#include <thread>

#include "util/error.h"
#include "util/interrupt.h"

extern char** environ;

namespace pba {

namespace {

std::vector<char*> c_argv(const std::vector<std::string>& argv) {
  std::vector<char*> out;
  for (const std::string& a : argv) out.push_back(const_cast<char*>(a.c_str()));
  out.push_back(nullptr);
  return out;
}

int exit_code(int status) {
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Starts argv[0] (searched on PATH when it has no '/') with stdout and stderr into `out_fd`.
pid_t spawn(const std::vector<std::string>& argv, int out_fd, int* error) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, out_fd, 1);
  posix_spawn_file_actions_adddup2(&fa, out_fd, 2);
  pid_t pid = -1;
  std::vector<char*> args = c_argv(argv);
  *error = posix_spawnp(&pid, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return *error ? -1 : pid;
}

}  // namespace

void run_children(std::vector<ChildTask>& tasks, int jobs) {
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0;
  auto stop_all = [&](int sig) {
    for (const auto& [pid, i] : running) kill(pid, SIGTERM);
    for (const auto& [pid, i] : running) waitpid(pid, nullptr, 0);
    throw Interrupted(sig);
  };
  while (next < tasks.size() || !running.empty()) {
    while (next < tasks.size() && static_cast<int>(running.size()) < std::max(1, jobs)) {
      ChildTask& t = tasks[next];
      const int fd = open(t.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
      if (fd < 0) throw InputError(t.log + ": cannot write the log: " + std::strerror(errno));
      int error = 0;
      const pid_t pid = spawn(t.argv, fd, &error);
      close(fd);
      if (pid < 0) throw InternalError("cannot start " + t.argv[0] + ": " + std::strerror(error));
      running[pid] = next++;
    }
    // Polling, not a blocking wait: a signal must be noticed while children run.
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (const int sig = interrupt_signal()) stop_all(sig);
    if (pid <= 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const std::size_t i = it->second;
    running.erase(it);
    if (tasks[i].done) tasks[i].done(exit_code(status));
  }
}

std::string self_executable() {
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw InternalError("cannot find the pba executable (/proc/self/exe): " + ec.message());
  // This is pba-core; its children (sweep variants, Slurm tasks) go through the launcher beside
  // it, so a signal while they start is handled (src/launcher/launcher.c).
  const std::filesystem::path launcher = p.parent_path() / "pba";
  if (p.filename() == "pba-core" && std::filesystem::exists(launcher, ec)) return launcher.string();
  return p.string();
}

std::string run_and_capture(const std::vector<std::string>& argv) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw InternalError(std::string("pipe: ") + std::strerror(errno));
  int error = 0;
  const pid_t pid = spawn(argv, fds[1], &error);
  close(fds[1]);
  std::string out;
  char buf[4096];
  for (ssize_t n; pid > 0 && (n = read(fds[0], buf, sizeof buf)) != 0;)
    if (n > 0)
      out.append(buf, static_cast<std::size_t>(n));
    else if (errno != EINTR)
      break;
  close(fds[0]);
  if (pid < 0) throw InputError("cannot run " + argv[0] + ": " + std::strerror(error));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (exit_code(status) != 0)
    throw InternalError(argv[0] + " failed (exit " + std::to_string(exit_code(status)) +
                        "): " + out);
  return out;
}

}  // namespace pba
