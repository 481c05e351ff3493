// pba-sim: the commands that need no renderer, video or figure library (simulate, validate),
// which the launcher (src/launcher/launcher.c) runs instead of pba-core. It maps none of
// OSMesa's, FFmpeg's or cairo's libraries, so a large simulation's memory is its own
// (libLLVM alone is about 43 MB resident in pba-core). Output and exit codes are pba-core's.
#include <CLI/CLI.hpp>

#include "app/cli_main.h"
#include "app/command.h"
#include "app/job_commands.h"

namespace {

void define_cli(CLI::App& app, pba::Command& c) {
  pba::define_simulate_cli(app, c);
  pba::define_validate_cli(app, c);
}

int run(pba::Command& c) {
  pba::apply_threads(c.jo.threads, pba::ThreadUse::Simulate);
  const pba::Summary summary(c.jo.quiet);
  if (*c.sim) run_simulate(c, summary);
  if (*c.validate) run_validate(c);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return pba::cli_main(argc, argv, define_cli, run);
}
