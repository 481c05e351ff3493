// Helpers for the end-to-end tests: a per-test scratch directory, running the `pba` binary as a
// child process (fork/exec, stdout and stderr captured, extra environment), small files.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>
#include "tests/test_paths.h"

namespace pba::e2e {

namespace fs = std::filesystem;

inline std::string source_dir() {
  return PBA_SOURCE_DIR;
}
inline std::string pba_binary() {
  return PBA_BINARY;
}

// "<tmp>/pba-e2e-<Suite>.<Test>-<pid>", created empty; removed on destruction unless the test
// failed (so actual and diff images stay for inspection) or PBA_KEEP_TEST_OUTPUT is set.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "x";
    for (char& c : name)
      if (c == '/') c = '_';
    path_ = fs::temp_directory_path() / ("pba-e2e-" + name + "-" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    const bool failed = ::testing::Test::HasFailure();
    if (failed || std::getenv("PBA_KEEP_TEST_OUTPUT")) {
      std::cerr << "[ e2e ] test output kept in " << path_ << "\n";
      return;
    }
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const fs::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

inline std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  if (!f) throw std::runtime_error("cannot write " + path);
}

// Entries of a directory, by file name (sorted).
inline std::vector<std::string> list_dir(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) names.push_back(e.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

inline std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : " ") + x;
  return s;
}

// The same files, byte for byte, in two directories (a must have some).
inline void expect_same_files(const fs::path& a, const fs::path& b) {
  const std::vector<std::string> names = list_dir(a);
  ASSERT_FALSE(names.empty()) << a;
  EXPECT_EQ(join(names), join(list_dir(b)));
  for (const std::string& n : names)
    EXPECT_TRUE(read_text((a / n).string()) == read_text((b / n).string()))
        << n << " differs between " << a << " and " << b;
}

struct ProcessResult {
  int exit_code = -1;   // exit status, or 128 + signal if the child was killed by a signal
  bool killed = false;  // killed by a signal (no handler ran), not exited
  std::string out, err;
  double seconds = 0;
};

// What else a child gets: a working directory, and resource limits: a file size limit
// (RLIMIT_FSIZE; with SIGXFSZ ignored by default, so a write past it fails with EFBIG like a
// full disk; pba itself must cope with SIGXFSZ too), an address-space limit (RLIMIT_AS) and
// an open-file limit (RLIMIT_NOFILE).
struct ChildOptions {
  fs::path cwd;                   // empty: the test's own
  long long max_file_bytes = -1;  // < 0: unlimited
  bool ignore_sigxfsz = true;
  long long max_address_bytes = -1;  // < 0: unlimited
  long long max_open_files = -1;     // < 0: unlimited
  fs::path program;                  // empty: PBA_BINARY (the launcher)
};

// A child process running PBA_BINARY (or options.program) with `args`; stdout/stderr go to files in
// `capture_dir`. `env` entries are set (or, with an empty value, unset) in the child only.
class Child {
 public:
  Child(const std::vector<std::string>& args, const fs::path& capture_dir,
        const std::map<std::string, std::string>& env = {}, const ChildOptions& options = {}) {
    static int counter = 0;
    const std::string tag = std::to_string(counter++);
    out_path_ = (capture_dir / ("stdout_" + tag + ".txt")).string();
    err_path_ = (capture_dir / ("stderr_" + tag + ".txt")).string();
    std::vector<std::string> argv_s = {options.program.empty() ? pba_binary()
                                                               : options.program.string()};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    start_ = std::chrono::steady_clock::now();
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      for (const auto& [k, v] : env) {
        if (v.empty())
          ::unsetenv(k.c_str());
        else
          ::setenv(k.c_str(), v.c_str(), 1);
      }
      const int o = ::open(out_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = ::open(err_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (o < 0 || e < 0) ::_exit(126);
      ::dup2(o, 1);
      ::dup2(e, 2);
      const int null_in = ::open("/dev/null", O_RDONLY);
      if (null_in >= 0) ::dup2(null_in, 0);
      if (!options.cwd.empty() && ::chdir(options.cwd.c_str()) != 0) ::_exit(125);
      if (options.max_file_bytes >= 0) {
        if (options.ignore_sigxfsz) ::signal(SIGXFSZ, SIG_IGN);
        const rlimit limit{static_cast<rlim_t>(options.max_file_bytes),
                           static_cast<rlim_t>(options.max_file_bytes)};
        if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) ::_exit(124);
      }
      for (const auto& [resource, value] : {std::pair{RLIMIT_AS, options.max_address_bytes},
                                            std::pair{RLIMIT_NOFILE, options.max_open_files}}) {
        const rlimit limit{static_cast<rlim_t>(value), static_cast<rlim_t>(value)};
        if (value >= 0 && ::setrlimit(resource, &limit) != 0) ::_exit(124);
      }
      std::vector<char*> argv;
      for (auto& a : argv_s) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
  }
  ~Child() {
    if (pid_ > 0 && !reaped_) {
      ::kill(pid_, SIGKILL);
      int st;
      ::waitpid(pid_, &st, 0);
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  pid_t pid() const { return pid_; }
  void signal(int sig) const { ::kill(pid_, sig); }

  // Whether the child has a handler for `sig` (SigCgt in /proc/PID/status). pba installs its
  // handlers first thing in main, once the dynamic loader has mapped its ~150 libraries (a
  // fraction of a second, more on a loaded machine); until then the launcher keeps SIGINT and
  // SIGTERM blocked (`blocks`: SigBlk).
  bool catches(int sig) const { return in_signal_set("SigCgt:", sig); }
  bool blocks(int sig) const { return in_signal_set("SigBlk:", sig); }

  // Whether the child is still running (reaps it if it has exited).
  bool running() {
    if (reaped_) return false;
    if (::waitpid(pid_, &status_, WNOHANG) == pid_) {
      reaped_ = true;
      end_ = std::chrono::steady_clock::now();
    }
    return !reaped_;
  }

  // Waits at most `timeout_s` from the start (then kills the child and fails the test).
  ProcessResult wait(double timeout_s = 120) {
    const auto deadline = start_ + std::chrono::duration<double>(timeout_s);
    while (running()) {
      if (std::chrono::steady_clock::now() > deadline) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, &status_, 0);
        reaped_ = true;
        end_ = std::chrono::steady_clock::now();
        ADD_FAILURE() << "pba did not finish within " << timeout_s << " s; killed";
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ProcessResult r;
    r.seconds = std::chrono::duration<double>(end_ - start_).count();
    r.exit_code = WIFEXITED(status_) ? WEXITSTATUS(status_) : 128 + WTERMSIG(status_);
    r.killed = WIFSIGNALED(status_);
    r.out = read_text(out_path_);
    r.err = read_text(err_path_);
    return r;
  }

  // Waits until `ready()` holds, the child has ended or `timeout_s` have passed since its start,
  // looking every `poll_s`; whether the child is still running.
  template <typename Ready>
  bool wait_until(Ready ready, double timeout_s, double poll_s = 0.02) {
    while (elapsed() < timeout_s && running() && !ready())
      std::this_thread::sleep_for(std::chrono::duration<double>(poll_s));
    return running();
  }

  // Seconds since the child was started.
  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  bool in_signal_set(const std::string& field, int sig) const {
    std::ifstream in("/proc/" + std::to_string(pid_) + "/status");
    std::string key;
    while (in >> key) {
      if (key == field) {
        std::string hex;
        in >> hex;
        return (std::stoull(hex, nullptr, 16) >> (sig - 1)) & 1u;
      }
      std::getline(in, key);
    }
    return false;
  }
  pid_t pid_ = -1;
  bool reaped_ = false;
  int status_ = 0;
  std::string out_path_, err_path_;
  std::chrono::steady_clock::time_point start_, end_;
};

inline ProcessResult run_pba(const std::vector<std::string>& args, const fs::path& capture_dir,
                             const std::map<std::string, std::string>& env = {},
                             double timeout_s = 120, const ChildOptions& options = {}) {
  Child c(args, capture_dir, env, options);
  return c.wait(timeout_s);
}

// For assertion messages.
inline std::string describe(const ProcessResult& r) {
  std::ostringstream o;
  o << "exit " << r.exit_code << (r.killed ? " (killed by the signal)" : "") << "\n--- stdout ---\n"
    << r.out << "--- stderr ---\n"
    << r.err;
  return o.str();
}

// Temporary files (".partial") in a directory, which no run may leave.
inline std::vector<std::string> partial_files(const fs::path& dir) {
  std::vector<std::string> found;
  for (const std::string& f : list_dir(dir))
    if (f.find(".partial") != std::string::npos) found.push_back(f);
  return found;
}

// A run ended by signal `sig` through pba's handler: exit 128 + sig and the "interrupted"
// message, not the signal's default action.
inline void expect_interrupted(const ProcessResult& r, int sig) {
  EXPECT_EQ(r.exit_code, 128 + sig) << describe(r);
  EXPECT_FALSE(r.killed) << "the handler must end pba, not the default action\n" << describe(r);
  EXPECT_NE(r.err.find("interrupted"), std::string::npos) << describe(r);
}

}  // namespace pba::e2e
