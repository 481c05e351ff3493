// Accuracy against run time, from the job files in bench/jobs/ run through the code `pba
// simulate` runs (parse_job -> build_scene -> Simulator; tests/pipeline/job_beam.h adds the
// measurement): the static cantilever under gravity against Timoshenko and Euler-Bernoulli
// beam theory over several spacings, the same beam held by plain pins and turned off the axes,
// the oscillating plate of Gray, Monaghan & Swift 2001 (3D: a clamped square beam plucked by a
// rigid rotation about its clamp) against the analytic period, the convergence order fitted
// from the spacings, and sweeps of neighbour count, support factor, time step (fraction of the
// step limit), volume stiffness and hourglass control. Writes one CSV row per run;
// scripts/plots draws error against wall time.
// Usage: accuracy_bench [--quick] [-o DIR] [--threads N] [--only cantilever|vibration|plate|sweeps]
//        [--n-h N]  (every study at N phyxels through the thickness only)
//        [--model stvk|neo_hookean]  (every run with this material model; default stvk)
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "../tests/pipeline/job_beam.h"

namespace pba {
namespace {

using Clock = std::chrono::steady_clock;

std::string job_path(const std::string& name) {
  return std::string(PBA_SOURCE_DIR) + "/bench/jobs/" + name + ".toml";
}

// What a run varies; `neighbors` and `cfl` 0 = the job's.
struct Settings {
  std::string job = "cantilever";  // bench/jobs/<job>.toml
  int n_h = 6;                     // phyxels through the thickness
  int neighbors = 0;
  double support_factor = 1.5;  // h = factor * r_bar (not a job key: RestStateSettings)
  double cfl = 0;
  double volume_stiffness = 0;  // times E
  double hourglass = 0;
  ElasticModel model = ElasticModel::StVK;  // every run's material model (--model)
};

struct Row {
  std::string sweep;
  double value = 0;
  Settings s;
  JobSpec job;
  beam::BeamRun run;
  double wall_s = 0, cpu_s = 0;
};

Row measure(const Settings& s, bool vibration) {
  const auto t0 = Clock::now();
  const std::clock_t c0 = std::clock();
  JobSpec job = beam::with_thickness_phyxels(load_job(job_path(s.job)), s.n_h);
  ObjectSpec& o = job.objects.at(0);
  if (s.neighbors > 0) o.neighbors = s.neighbors;
  if (s.cfl > 0) job.simulation.cfl = s.cfl;
  o.material.volume_stiffness = s.volume_stiffness * o.material.young;
  o.material.hourglass = s.hourglass;
  o.material.model = s.model;
  const double support = s.support_factor;
  const beam::Adjust adjust = [support](SimulationSetup& setup) {
    setup.rest.support_factor = support;
  };
  Row r;
  r.s = s;
  r.job = job;
  r.run = vibration ? beam::vibration_period(job, 2.5, adjust) : beam::static_tip(job, adjust);
  r.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  r.cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  return r;
}

// Least-squares slope of log|error| against log(spacing).
double convergence_order(const std::vector<Row>& rows) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (const Row& r : rows) {
    if (!r.run.ok || r.run.error() == 0) continue;
    const double x = std::log(r.job.objects[0].phyxel_spacing),
                 y = std::log(std::abs(r.run.error()));
    sx += x, sy += y, sxx += x * x, sxy += x * y, ++n;
  }
  if (n < 2) return NAN;
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

void print_row(const Row& r, std::FILE* csv) {
  const beam::BeamRun& b = r.run;
  const ObjectSpec& o = r.job.objects[0];
  std::fprintf(stderr,
               "%-18s %-16s %8.3g  n_h %2d  phyxels %6zu  nb %5.1f  substeps %7zu  %6.2f s wall "
               "%6.2f s cpu  sim %.5e  ref %.5e  err %+7.2f%%  (EB %+7.2f%%)%s\n",
               r.s.job.c_str(), r.sweep.c_str(), r.value, r.s.n_h, b.phyxels, b.neighbors,
               b.substeps, r.wall_s, r.cpu_s, b.simulated, b.reference, 100 * b.error(),
               100 * b.error_eb(), b.ok ? "" : "  NOT SETTLED");
  std::fprintf(csv,
               "%s,%s,%g,bench/jobs/%s.toml,%d,%g,%d,%g,%g,%g,%g,%zu,%.2f,%zu,%.4f,%.4f,%.6e,%.6e,"
               "%.6f,%.6e,%.6f,%d\n",
               r.s.job.c_str(), r.sweep.c_str(), r.value, r.s.job.c_str(), r.s.n_h,
               o.phyxel_spacing, o.neighbors, r.s.support_factor, r.job.simulation.cfl,
               r.s.volume_stiffness, r.s.hourglass, b.phyxels, b.neighbors, b.substeps, r.wall_s,
               r.cpu_s, b.simulated, b.reference, b.error(), b.reference_eb, b.error_eb(),
               b.ok ? 1 : 0);
  std::fflush(csv);
}

}  // namespace
}  // namespace pba

int main(int argc, char** argv) {
  using namespace pba;
  bool quick = false;
  int only_n = 0;
  std::string dir = ".", only;
  ElasticModel model = ElasticModel::StVK;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick"))
      quick = true;
    else if (!std::strcmp(argv[i], "-o") && i + 1 < argc)
      dir = argv[++i];
    else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc)
      omp_set_num_threads(std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--only") && i + 1 < argc)
      only = argv[++i];
    else if (!std::strcmp(argv[i], "--n-h") && i + 1 < argc)
      only_n = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--model") && i + 1 < argc &&
             (!std::strcmp(argv[i + 1], "stvk") || !std::strcmp(argv[i + 1], "neo_hookean")))
      model = !std::strcmp(argv[++i], "stvk") ? ElasticModel::StVK : ElasticModel::NeoHookean;
    else {
      std::fprintf(
          stderr,
          "usage: %s [--quick] [-o DIR] [--threads N] [--only cantilever|vibration|plate|sweeps] "
          "[--n-h N] [--model stvk|neo_hookean]\n",
          argv[0]);
      return 2;
    }
  }
  std::filesystem::create_directories(dir);
  const std::string path = (std::filesystem::path(dir) / "accuracy.csv").string();
  std::FILE* csv = std::fopen(path.c_str(), "w");
  if (!csv) {
    std::fprintf(stderr, "cannot write %s\n", path.c_str());
    return 1;
  }
  std::fprintf(csv,
               "case,sweep,value,job,n_h,spacing,neighbors,support_factor,cfl,volume_stiffness,"
               "hourglass,phyxels,neighbors_mean,substeps,wall_s,cpu_s,simulated,reference,error,"
               "reference_eb,error_eb,settled\n");

  std::size_t rows = 0;
  auto run = [&](const Settings& s, const char* sweep, double value) {
    Row r = measure(s, s.job == "plate" || std::strcmp(sweep, "vibration") == 0);
    r.sweep = sweep;
    r.value = value;
    print_row(r, csv);
    ++rows;
    return r;
  };
  auto at = [&](const char* job, int n_h) {
    Settings s;
    s.job = job;
    s.n_h = only_n > 0 ? only_n : n_h;
    s.model = model;
    return s;
  };
  // The spacing studies' n_h, or only --n-h.
  auto list = [&](std::vector<int> full, std::vector<int> short_list) {
    return only_n > 0 ? std::vector<int>{only_n} : quick ? short_list : full;
  };

  std::vector<Row> cant, plt;
  try {
    if (only.empty() || only == "cantilever") {
      for (int n : list({4, 6, 8, 10}, {4, 6}))
        cant.push_back(run(at("cantilever", n), "spacing", n));
      for (int n : list({4, 6, 8}, {6})) run(at("cantilever_pinned", n), "spacing", n);
      for (int n : list({6}, {6})) run(at("cantilever_rotated", n), "spacing", n);
    }
    // The cantilever job's first bending period: released straight under gravity, it swings
    // about its static deflection (the fit takes the offset).
    if (only.empty() || only == "vibration")
      for (int n : list({4, 6, 8}, {6})) run(at("cantilever", n), "vibration", n);
    if (only.empty() || only == "plate")
      for (int n : list({4, 6, 8}, {4})) plt.push_back(run(at("plate", n), "spacing", n));

    if (only.empty() || only == "sweeps") {
      // Sweeps on the cantilever at a mid resolution; one setting changed at a time.
      const int n = quick ? 4 : 6;
      auto sweep = [&](const char* name, auto set, std::vector<double> values) {
        for (double v : values) {
          Settings s = at("cantilever", n);
          set(s, v);
          run(s, name, v);
        }
      };
      sweep(
          "neighbors", [](Settings& s, double v) { s.neighbors = static_cast<int>(v); },
          quick ? std::vector<double>{10, 24} : std::vector<double>{10, 16, 24, 32});
      sweep(
          "support_factor", [](Settings& s, double v) { s.support_factor = v; },
          quick ? std::vector<double>{1.25, 2.0} : std::vector<double>{1.25, 1.5, 2.0});
      sweep(
          "cfl", [](Settings& s, double v) { s.cfl = v; },
          quick ? std::vector<double>{0.5} : std::vector<double>{0.25, 0.5, 0.9});
      sweep(
          "volume_stiffness", [](Settings& s, double v) { s.volume_stiffness = v; },
          quick ? std::vector<double>{1.0} : std::vector<double>{0.1, 1.0});
      sweep(
          "hourglass", [](Settings& s, double v) { s.hourglass = v; },
          quick ? std::vector<double>{0.1} : std::vector<double>{0.02, 0.1, 0.5});
      // The time step on the plate, where it matters (dynamics), and its clamp.
      if (!quick) {
        for (double f : {0.25, 0.5}) {
          Settings s = at("plate", 4);
          s.cfl = f;
          run(s, "cfl", f);
        }
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "accuracy_bench: %s\n", e.what());
    return 1;
  }
  std::fclose(csv);
  if (cant.size() >= 2)
    std::printf("cantilever convergence order (|error| ~ spacing^p): p = %.2f\n",
                convergence_order(cant));
  if (plt.size() >= 2)
    std::printf("plate convergence order (|error| ~ spacing^p): p = %.2f\n",
                convergence_order(plt));
  std::printf("wrote %s (%zu rows)\n", path.c_str(), rows);
  return 0;
}
