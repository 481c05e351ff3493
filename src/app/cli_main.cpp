#include "app/cli_main.h"

#include <malloc.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <new>

#include "app/cli_support.h"
#include "pipeline/resource_estimate.h"
#include "util/error.h"
#include "util/interrupt.h"
#include "util/version.h"

namespace pba {

int cli_main(int argc, char** argv, void (*define)(CLI::App&, Command&), int (*run)(Command&)) {
  // Arrays over 1 MiB get their own mapping, given back when freed: glibc's default threshold
  // grows with the arrays freed, and the set-up's freed search rows then stay resident under
  // the simulator's arrays (1M phyxels: 32 MB of the peak, docs/performance.md).
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
  install_interrupt_handlers();  // before anything slow: loading a job can take a while
  CLI::App app{"pba: point-based animation of elastic, plastic and melting objects"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("pba ") + pba_version());
  Command c;
  define(app, c);

  // A word that names no subcommand gets pba's own message (CLI11 would say "A
  // subcommand is required"); options of the wrong kind get the pba: prefix
  // like every other error.
  std::vector<std::string> names;
  for (const CLI::App* s : app.get_subcommands({})) names.push_back(s->get_name());
  if (argc > 1 && argv[1][0] != '-' &&
      std::find(names.begin(), names.end(), argv[1]) == names.end()) {
    std::cerr << "pba: error: " << unknown_subcommand_message(argv[1], names) << "\n";
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "pba: error: " << e.what() << " (pba --help lists the options)\n";
    return 2;
  }

  const auto started = std::filesystem::file_time_type::clock::now();
  try {
    return run(c);
  } catch (const Interrupted& e) {
    const std::vector<std::string> left = files_left(c.kept_dirs, started);
    const std::string said = "pba: interrupted" + (e.at.empty() ? "" : " " + e.at) + "; ";
    if (!e.left.empty()) std::cerr << said << e.left << "\n";
    if (left.empty()) {
      if (e.left.empty()) std::cerr << said << "no output was left under the requested names\n";
    } else {
      std::cerr << (e.left.empty() ? said : "pba: ")
                << "unfinished outputs were removed; finished files remain in\n";
      for (const std::string& l : left) std::cerr << "  " << l << "\n";
    }
    return 128 + e.signal;
  } catch (const InputError& e) {
    std::cerr << "pba: error: " << e.what() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    const std::string note = memory_estimate_note();
    std::cerr << "pba: internal error: out of memory" << (note.empty() ? "" : ": " + note)
              << "; use a larger phyxel_spacing or surfel_spacing, or a smaller frame\n";
    return 1;
  } catch (const SimulationError& e) {
    std::cerr << "pba: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "pba: internal error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace pba
