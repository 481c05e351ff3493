// main() of pba-core and pba-sim: the signal handlers and allocator set-up before anything else,
// the command line parsed with pba's messages, and pba's exit codes for what `run` throws: 0
// success, 2 bad input, 1 internal failure or instability, 128 + signal when interrupted.
#pragma once

#include <CLI/CLI.hpp>

#include "app/command.h"

namespace pba {

// `define` adds the executable's subcommands to the app; `run` runs the parsed one.
int cli_main(int argc, char** argv, void (*define)(CLI::App&, Command&), int (*run)(Command&));

}  // namespace pba
