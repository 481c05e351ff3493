#include "tools/stress_report.h"

#include <algorithm>
#include <sstream>

namespace pba {

namespace {

// "damping 0.002 s" when every case has it, else "damping 0 to 0.003 s".
std::string value_range(const std::vector<StressResult>& results, double StressResult::*field,
                        const char* name, const char* unit) {
  double lo = results[0].*field, hi = lo;
  for (const StressResult& r : results) {
    lo = std::min(lo, r.*field);
    hi = std::max(hi, r.*field);
  }
  std::string range = format_number("%g", lo);
  if (hi != lo) range += " to " + format_number("%g", hi);
  return std::string(name) + " " + range + unit;
}

// Which material the run used (--damping, --hourglass): " (damping 0 s, hourglass 0.1)".
std::string material_note(const std::vector<StressResult>& results) {
  if (results.empty()) return "";
  return " (" + value_range(results, &StressResult::damping, "damping", " s") + ", " +
         value_range(results, &StressResult::hourglass, "hourglass", "") + ")";
}

}  // namespace

std::string stress_markdown(const std::vector<StressResult>& results,
                            const std::vector<StepSearch>& searches) {
  std::ostringstream o;
  int counts[3] = {0, 0, 0};
  for (const StressResult& r : results) ++counts[static_cast<int>(r.outcome)];
  o << "| group | case | phyxels | step (s) | step / CFL formula | step / (2/omega) | substeps "
       "| t reached (s) | energy change / scale | outcome | message | wall (s) |\n";
  o << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const StressResult& r : results) {
    std::string msg = r.message;
    for (char& ch : msg)
      if (ch == '|') ch = '/';
    o << "| " << r.group << " | " << r.name << " | " << r.phyxels << " | "
      << format_number("%.3g", r.time_step) << " | "
      << format_number("%.3f", r.time_step / r.cfl_formula) << " | "
      << format_number("%.3f", r.time_step / r.stable_limit) << " | " << r.substeps << " | "
      << format_number("%.3g", r.sim_time) << " | " << format_number("%+.3f", r.energy_change)
      << " | " << to_string(r.outcome) << " | " << msg << " | " << format_number("%.2f", r.wall_s)
      << " |\n";
  }
  o << "\n"
    << results.size() << " cases: " << counts[0] << " stable, " << counts[1]
    << " stopped by the watchdog, " << counts[2] << " exploded" << material_note(results) << ".\n";
  if (!searches.empty()) {
    o << "\nLargest stable time step (bisection on time_step, the simulator's limit off):\n\n";
    o << "| case | CFL formula r/c (s) | 2/omega_max (s) | largest stable (s) | largest / CFL "
         "formula | largest / (2/omega) | default step / largest |\n";
    o << "|---|---|---|---|---|---|---|\n";
    for (const StepSearch& s : searches)
      o << "| " << s.name << " | " << format_number("%.3g", s.cfl_formula) << " | "
        << format_number("%.3g", s.stable_limit) << " | " << format_number("%.3g", s.largest_stable)
        << " | " << format_number("%.2f", s.largest_stable / s.cfl_formula) << " | "
        << format_number("%.2f", s.largest_stable / s.stable_limit) << " | "
        << format_number("%.2f", s.default_step / s.largest_stable) << " |\n";
  }
  return o.str();
}

std::string stress_csv(const std::vector<StressResult>& results,
                       const std::vector<StepSearch>& searches) {
  std::ostringstream o;
  o << "kind,group,case,young,poisson,damping,hourglass,phyxels,step_factor,time_step,cfl_formula,"
       "stable_limit,"
       "substeps,sim_time,energy_change,outcome,wall_s,message\n";
  const auto quoted = [](std::string s) {
    for (char& ch : s)
      if (ch == '"') ch = '\'';
    return "\"" + s + "\"";
  };
  for (const StressResult& r : results)
    o << "case," << r.group << "," << quoted(r.name) << "," << r.young << "," << r.poisson << ","
      << r.damping << "," << r.hourglass << "," << r.phyxels << "," << r.step_factor << ","
      << r.time_step << "," << r.cfl_formula << "," << r.stable_limit << "," << r.substeps << ","
      << r.sim_time << "," << r.energy_change << "," << to_string(r.outcome) << "," << r.wall_s
      << "," << quoted(r.message) << "\n";
  for (const StepSearch& s : searches)
    o << "largest_stable_step,search," << quoted(s.name) << "," << s.young << "," << s.poisson
      << ",,,,," << s.largest_stable << "," << s.cfl_formula << "," << s.stable_limit
      << ",,,,,,\"default step " << s.default_step << "\"\n";
  return o.str();
}

}  // namespace pba
