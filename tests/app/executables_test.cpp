// pba's executables (docs/design.md): the launcher runs simulate and validate with pba-sim, which
// maps none of the renderer's, video's and figure's libraries (a large simulation's memory,
// docs/performance.md), and every other command with pba-core; the two give the same output and
// exit codes for the commands they share.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "../pipeline/e2e_util.h"
#include "../pipeline/test_jobs.h"

namespace pba {
namespace {

using e2e::TempDir;
using test::kSlowSceneJob;
namespace fs = std::filesystem;

const std::vector<std::string> kRenderLibraries = {
    "libLLVM", "libOSMesa", "libavcodec", "libavutil", "libavformat", "libswscale", "libcairo"};

fs::path pba_core() {
  return fs::path(e2e::pba_binary()).parent_path() / "pba-core";
}

struct Mapped {
  std::string exe, maps;  // /proc/PID/exe's target, /proc/PID/maps
};

// What a child maps once its main runs (its handlers are installed after the loader is done).
Mapped mapped(e2e::Child& child) {
  child.wait_until([&] { return child.catches(SIGTERM); }, 120, 0.01);
  const std::string proc = "/proc/" + std::to_string(child.pid());
  std::error_code ec;
  Mapped m{fs::read_symlink(proc + "/exe", ec).filename().string(), e2e::read_text(proc + "/maps")};
  EXPECT_TRUE(child.running()) << "the job ended before its mappings were read";
  return m;
}

bool maps_library(const Mapped& m, const std::string& name) {
  return m.maps.find("/" + name) != std::string::npos;
}

TEST(Executables, SimulateAndValidateMapNoRenderLibraries) {
  TempDir tmp;
  const std::string job = tmp.file("slow.toml");
  e2e::write_text(job, kSlowSceneJob);
  for (const std::string command : {"simulate", "validate"}) {
    e2e::Child child({command, job, "--quiet"}, tmp.path());
    const Mapped m = mapped(child);
    EXPECT_EQ(m.exe, "pba-sim") << command;
    EXPECT_TRUE(maps_library(m, "libgomp")) << command << ": the mappings were not read\n"
                                            << m.maps;
    for (const std::string& lib : kRenderLibraries)
      EXPECT_FALSE(maps_library(m, lib)) << command << " maps " << lib << "\n" << m.maps;
  }
  // The check can see them: pba-core, with every command, maps them all.
  e2e::ChildOptions core;
  core.program = pba_core();
  e2e::Child child({"validate", job}, tmp.path(), {}, core);
  const Mapped m = mapped(child);
  EXPECT_EQ(m.exe, "pba-core");
  for (const std::string& lib : kRenderLibraries)
    EXPECT_TRUE(maps_library(m, lib)) << "pba-core does not map " << lib << "\n" << m.maps;
}

// The same run through the launcher (pba-sim) and pba-core: the same exit code, stdout, stderr
// (pba-core's name replaced by the launcher's) and exported files, byte for byte.
TEST(Executables, LauncherRunsSimulateAndValidateLikePbaCore) {
  TempDir tmp;
  const std::string good = e2e::source_dir() + "/tests/jobs/good/minimal.toml";
  const std::string sphere = e2e::source_dir() + "/tests/golden/sphere_drop.toml";
  const std::string bad = e2e::source_dir() + "/tests/jobs/bad/box_size_negative.toml";
  const std::vector<std::vector<std::string>> runs = {
      {"validate", good},
      {"validate", bad},
      {"validate", tmp.file("missing.toml")},
      {"simulate", "--help"},
      {"simulate", sphere, "--bogus"},
      {"simulate", sphere, "--threads", "x"},
      {"simulate", sphere, "--quiet", "--threads", "2", "--set", "simulation.duration=0.05",
       "--export", "EXPORT"},
  };
  e2e::ChildOptions core;
  core.program = pba_core();
  for (std::vector<std::string> args : runs) {
    std::string what;
    for (const std::string& a : args) what += " " + a;
    std::vector<std::string> core_args = args;
    for (std::size_t i = 0; i < args.size(); ++i)
      if (args[i] == "EXPORT") args[i] = tmp.file("launcher"), core_args[i] = tmp.file("core");
    const e2e::ProcessResult a = e2e::run_pba(args, tmp.path());
    const e2e::ProcessResult b = e2e::run_pba(core_args, tmp.path(), {}, 120, core);
    std::string b_out = b.out;
    for (std::size_t at; (at = b_out.find(core.program.string())) != std::string::npos;)
      b_out.replace(at, core.program.string().size(), e2e::pba_binary());
    EXPECT_EQ(a.exit_code, b.exit_code) << what;
    EXPECT_EQ(a.out, b_out) << what;
    EXPECT_EQ(a.err, b.err) << what;
    if (args != core_args) e2e::expect_same_files(tmp.file("launcher"), tmp.file("core"));
  }
}

// Processes that keep every core busy until the object goes away.
class BusyCores {
 public:
  explicit BusyCores(unsigned count) {
    for (unsigned k = 0; k < count; ++k) {
      const pid_t pid = ::fork();
      if (pid == 0) {
        volatile unsigned long spin = 0;
        for (;;) spin = spin + 1;
      }
      if (pid > 0) pids_.push_back(pid);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ~BusyCores() {
    for (pid_t pid : pids_) ::kill(pid, SIGKILL), ::waitpid(pid, nullptr, 0);
  }
  BusyCores(const BusyCores&) = delete;
  BusyCores& operator=(const BusyCores&) = delete;

 private:
  std::vector<pid_t> pids_;
};

std::string wait_policy(const e2e::ProcessResult& r) {
  const std::string key = "OpenMP wait policy: ";
  const std::size_t at = r.out.find(key);
  if (at == std::string::npos) return "(none in the output)\n" + e2e::describe(r);
  return r.out.substr(at + key.size(), r.out.find('\n', at) - at - key.size());
}

// --threads 0 (automatic) is OMP_NUM_THREADS where it is set, as batch systems expect.
TEST(Executables, AutomaticThreadsFollowOmpNumThreads) {
  TempDir tmp;
  const auto threads = [&](const std::map<std::string, std::string>& env) {
    const e2e::ProcessResult r = e2e::run_pba({"info"}, tmp.path(), env);
    const std::size_t at = r.out.find("threads: ");
    return at == std::string::npos ? "(none)\n" + e2e::describe(r)
                                   : r.out.substr(at, r.out.find('\n', at) - at);
  };
  EXPECT_EQ(threads({{"OMP_NUM_THREADS", "1"}}), "threads: 1 (OpenMP)");
  EXPECT_EQ(threads({{"OMP_NUM_THREADS", "3,1"}}), "threads: 3 (OpenMP)");
  EXPECT_EQ(threads({{"OMP_NUM_THREADS", ""}}),
            "threads: " + std::to_string(std::thread::hardware_concurrency()) + " (OpenMP)");
}

// libgomp reads the policy when it loads, so the launcher chooses it: passive when the cores are
// busy with other work (spinning threads there ran 5-15x slower), and never over the user's own.
TEST(Executables, LauncherMakesOpenMPWaitPassiveWhenTheCoresAreBusy) {
  const unsigned cores = std::thread::hardware_concurrency();
  if (cores < 2) GTEST_SKIP() << "one core: a single OpenMP thread never waits at a barrier";
  TempDir tmp;
  const BusyCores busy(cores);
  EXPECT_EQ(wait_policy(e2e::run_pba({"info"}, tmp.path())), "passive");
  EXPECT_EQ(wait_policy(e2e::run_pba({"info"}, tmp.path(), {{"OMP_WAIT_POLICY", "active"}})),
            "active");
  EXPECT_EQ(wait_policy(e2e::run_pba({"info"}, tmp.path(), {{"GOMP_SPINCOUNT", "1000000"}})),
            "libgomp's default (spin, then sleep)");
}

}  // namespace
}  // namespace pba
