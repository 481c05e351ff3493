#include "tools/stress_suite.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "tools/stress_cases.h"
#include "tools/stress_report.h"

namespace pba {

int run_stress(const StressOptions& opt) {
  std::vector<StressResult> results;
  const auto with_model = [&](StressCase c) {
    for (BodySetup& b : c.setup.bodies) {
      if (opt.model) b.material.model = *opt.model;
      if (opt.damping) b.material.damping = *opt.damping;
      if (opt.hourglass) b.material.hourglass = *opt.hourglass;
    }
    return c;
  };
  for (const StressCase& case_as_built : stress_cases(opt.quick)) {
    if (!opt.group.empty() && case_as_built.group != opt.group) continue;
    if (!opt.name.empty() && case_as_built.name.find(opt.name) == std::string::npos) continue;
    const StressCase c = with_model(case_as_built);
    results.push_back(run_stress_case(c));
    const StressResult& r = results.back();
    if (!opt.quiet)
      std::fprintf(stderr, "%-9s %-8s %-55s %.2fs\n", to_string(r.outcome), r.group.c_str(),
                   r.name.c_str(), r.wall_s);
  }
  std::vector<StepSearch> searches;
  for (const StressCase& c : step_search_cases(opt.quick)) {
    if (!opt.group.empty() || !opt.name.empty()) break;
    searches.push_back(largest_stable_step(with_model(c), opt.quick ? 3 : 7));
    if (!opt.quiet)
      std::fprintf(stderr, "largest stable step %-40s %.3g s\n", c.name.c_str(),
                   searches.back().largest_stable);
  }
  const std::string md = stress_markdown(results, searches);
  std::cout << md;
  if (!opt.output_dir.empty()) {
    std::filesystem::create_directories(opt.output_dir);
    std::ofstream(std::filesystem::path(opt.output_dir) / "stress.md") << md;
    std::ofstream(std::filesystem::path(opt.output_dir) / "stress.csv")
        << stress_csv(results, searches);
  }
  int exploded = 0;
  for (const StressResult& r : results) exploded += r.outcome == StressOutcome::Exploded;
  return exploded;
}

}  // namespace pba
