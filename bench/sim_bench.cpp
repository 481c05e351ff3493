// Throughput of Simulator::step in phyxel-steps per second on the boxes of bench/jobs/box_1k,
// box_10k and box_100k.toml (1 cm lattices, 16-neighbour r_bar, elastic + volume term, no
// colliders), with 1 and 2 OpenMP threads; plus damping on (implicit CG, mean iterations per
// step), hourglass on, and both (box_10k_damped.toml, what every job in render_jobs/ uses:
// damping 0.0005-0.004 s, hourglass 0.1).
// Besides Google Benchmark's output it prints a plain table and writes it as CSV, with the
// simulator's state bytes per phyxel and the mean neighbour count, to `-o FILE` (default
// bench_sim.csv in the build's bench/ folder).
// With --benchmark_repetitions=N the table shows the best of the N runs.
//
// `sim_bench --steps N SIZE VARIANT` (SIZE 0/1/2 = 1k/10k/100k, VARIANT 0-3 = elastic+volume,
// +damping, +hourglass, +damping+hg) builds one simulator, takes N steps and prints the CPU
// time per step: under `valgrind --tool=cachegrind --cache-sim=no` with N = 0 and N = 5 the
// difference of the instruction counts is that of 5 steps, whatever else loads the machine.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "job/job_parser.h"
#include "pipeline/scene_builder.h"
#include "sim/simulator.h"

namespace {

using pba::Vec3;

enum class Variant { Elastic, Damping, Hourglass, DampingHourglass };
const char* variant_name(Variant v) {
  return v == Variant::Elastic     ? "elastic+volume"
         : v == Variant::Damping   ? "+damping"
         : v == Variant::Hourglass ? "+hourglass"
                                   : "+damping+hg";
}
bool damped(Variant v) {
  return v == Variant::Damping || v == Variant::DampingHourglass;
}

// The scene of bench/jobs/box_SIZE.toml (box_10k_damped.toml for the render jobs'
// configuration at 10k), parsed and sampled by the same code as a user's job
// (load_job -> build_scene), the variant's material keys set like --set; then a smooth initial
// velocity field, so the body deforms and the damping solve has work to do.
pba::SimulationSetup box_setup(const char* size, Variant v) {
  const std::string jobs = std::string(PBA_SOURCE_DIR) + "/bench/jobs/";
  std::string file = jobs + "box_" + size + ".toml";
  std::vector<pba::Override> set;
  const auto key = [&](const std::string& k) { set.push_back(pba::parse_set_option(k)); };
  if (v == Variant::Damping) key("object[0].material.damping=0.01");
  if (v == Variant::Hourglass) key("object[0].material.hourglass=0.1");
  if (v == Variant::DampingHourglass) {
    if (std::string(size) == "10k") {
      file = jobs + "box_10k_damped.toml";
    } else {
      key("object[0].material.damping=0.002");
      key("object[0].material.hourglass=0.1");
    }
  }
  pba::SimulationSetup s = pba::build_scene(pba::load_job(file, set), false, false).sim;
  pba::BodySetup& b = s.bodies.at(0);
  Vec3 low = b.rest.at(0), high = low;
  for (const Vec3& x : b.rest) low = low.cwiseMin(x), high = high.cwiseMax(x);
  const double length = high.x() - low.x() + 0.01;  // the box's edge: one spacing past the centres
  b.velocity.clear();
  for (const Vec3& r : b.rest) {
    const Vec3 x = r - low + Vec3::Constant(0.005);  // from the box's corner
    b.velocity.emplace_back(0.0, 0.2 * std::sin(x.x() / length * 3.14159), -0.1 * x.y());
  }
  return s;
}

struct Size {
  const char* label;  // bench/jobs/box_LABEL.toml
};
constexpr Size kSizes[] = {{"1k"}, {"10k"}, {"100k"}};

// Simulators are built once per (size, variant) and reused by every run of that case.
pba::Simulator& simulator(int size, Variant v) {
  static std::map<std::pair<int, Variant>, std::unique_ptr<pba::Simulator>> cache;
  auto& sim = cache[{size, v}];
  if (!sim) {
    sim = std::make_unique<pba::Simulator>(box_setup(kSizes[size].label, v));
  }
  return *sim;
}

struct Row {
  std::string size, variant;
  int threads = 0;
  std::size_t phyxels = 0;
  double steps_per_s = 0, cg_per_step = 0, bytes_per_phyxel = 0, neighbors = 0;
};
std::map<std::string, Row> g_rows;  // by benchmark name; the last (measured) run wins
std::vector<std::string> g_order;   // registration order, for the table

void step_bench(benchmark::State& state, const std::string& name, int size, Variant v,
                int threads) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  pba::Simulator& sim = simulator(size, v);
  const double dt = sim.time_step();
  sim.step(dt);  // warm caches and the thread pool
  const std::size_t iter0 = sim.damping_iterations(), steps0 = sim.substeps();
  for (auto _ : state) sim.step(dt);
  omp_set_num_threads(before);

  const std::size_t n = sim.phyxels().size();
  const double steps = double(sim.substeps() - steps0);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
  state.counters["phyxels"] = double(n);
  state.counters["threads"] = threads;
  state.counters["bytes/phyxel"] = double(sim.state_bytes()) / double(n);
  state.counters["neighbours"] = sim.rest_report().neighbors_mean;
  if (damped(v)) state.counters["cg/step"] = double(sim.damping_iterations() - iter0) / steps;

  Row r;
  r.size = kSizes[size].label;
  r.variant = variant_name(v);
  r.threads = threads;
  r.phyxels = n;
  r.bytes_per_phyxel = double(sim.state_bytes()) / double(n);
  r.neighbors = sim.rest_report().neighbors_mean;
  r.cg_per_step = damped(v) ? double(sim.damping_iterations() - iter0) / steps : 0;
  r.steps_per_s = g_rows[name].steps_per_s;  // filled by the reporter, best over repetitions
  g_rows[name] = r;
}

// Captures Google Benchmark's real-time measurement for the plain table: iteration runs only
// (not the mean/median/stddev aggregates), the best of any repetitions, since the machine is
// shared and slowdowns come from outside.
class TableReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.run_type != Run::RT_Iteration || run.iterations == 0) continue;
      // The run's name carries suffixes such as "/min_time:0.500/real_time".
      const std::string full = run.benchmark_name();
      auto it = g_rows.find(full.substr(0, full.find("/min_time")));
      if (it == g_rows.end()) continue;
      const double seconds = run.GetAdjustedRealTime() * 1e-9;  // per iteration (ns unit)
      it->second.steps_per_s =
          std::max(it->second.steps_per_s, double(it->second.phyxels) / seconds);
    }
    ConsoleReporter::ReportRuns(runs);
  }
};

void register_all() {
  for (int size = 0; size < 3; ++size)
    for (int t : {1, 2}) {
      const std::string name = std::string("step/") + kSizes[size].label +
                               "/elastic+volume/threads:" + std::to_string(t);
      g_order.push_back(name);
      benchmark::RegisterBenchmark(
          name.c_str(),
          [=](benchmark::State& s) { step_bench(s, name, size, Variant::Elastic, t); })
          ->UseRealTime()
          ->Unit(benchmark::kNanosecond)
          ->MinTime(0.5);
    }
  for (Variant v : {Variant::Damping, Variant::Hourglass, Variant::DampingHourglass})
    for (int t : {1, 2}) {
      const std::string name =
          std::string("step/10k/") + variant_name(v) + "/threads:" + std::to_string(t);
      g_order.push_back(name);
      benchmark::RegisterBenchmark(name.c_str(),
                                   [=](benchmark::State& s) { step_bench(s, name, 1, v, t); })
          ->UseRealTime()
          ->Unit(benchmark::kNanosecond)
          ->MinTime(0.5);
    }
}

void write_table(const std::string& csv_path) {
  std::printf("\nSimulator::step on %u hardware threads\n", std::thread::hardware_concurrency());
  std::printf("%-6s %-15s %7s %8s %14s %8s %12s %10s\n", "size", "variant", "threads", "phyxels",
              "Mphyxel-step/s", "cg/step", "bytes/phyxel", "neighbours");
  std::FILE* csv = std::fopen(csv_path.c_str(), "w");
  if (!csv) std::fprintf(stderr, "sim_bench: cannot write %s\n", csv_path.c_str());
  if (csv)
    std::fprintf(csv,
                 "size,variant,threads,phyxels,phyxel_steps_per_s,cg_per_step,bytes_per_phyxel,"
                 "mean_neighbours\n");
  for (const std::string& name : g_order) {
    const Row& r = g_rows[name];
    if (r.phyxels == 0) continue;  // left out by --benchmark_filter
    std::printf("%-6s %-15s %7d %8zu %14.3f %8.2f %12.0f %10.2f\n", r.size.c_str(),
                r.variant.c_str(), r.threads, r.phyxels, r.steps_per_s * 1e-6, r.cg_per_step,
                r.bytes_per_phyxel, r.neighbors);
    if (csv)
      std::fprintf(csv, "%s,%s,%d,%zu,%.6g,%.4g,%.1f,%.3f\n", r.size.c_str(), r.variant.c_str(),
                   r.threads, r.phyxels, r.steps_per_s, r.cg_per_step, r.bytes_per_phyxel,
                   r.neighbors);
  }
  if (csv) std::fclose(csv);
}

int fixed_steps(int steps, int size, int variant) {
  pba::Simulator& sim = simulator(size, static_cast<Variant>(variant));
  const double dt = sim.time_step();
  const std::clock_t c0 = std::clock();
  const double w0 = omp_get_wtime();
  for (int k = 0; k < steps; ++k) sim.step(dt);
  const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC, wall = omp_get_wtime() - w0;
  std::printf(
      "%d steps, %zu phyxels, %s, %d threads: %.3f ms wall, %.3f ms CPU per step (%.2f M "
      "phyxel-steps/s), %.2f CG iterations per step\n",
      steps, sim.phyxels().size(), variant_name(static_cast<Variant>(variant)),
      omp_get_max_threads(), steps ? 1e3 * wall / steps : 0.0, steps ? 1e3 * cpu / steps : 0.0,
      wall > 0 ? 1e-6 * steps * double(sim.phyxels().size()) / wall : 0.0,
      steps ? double(sim.damping_iterations()) / steps : 0.0);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 5 && std::string(argv[1]) == "--steps")
    return fixed_steps(std::atoi(argv[2]), std::atoi(argv[3]), std::atoi(argv[4]));
  std::string csv_path = PBA_BENCH_OUTPUT_DIR "/bench_sim.csv";
  for (int i = 1; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "-o") {
      csv_path = argv[i + 1];
      for (int k = i; k + 2 < argc + 1; ++k) argv[k] = argv[k + 2];
      argc -= 2;
      break;
    }
  register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  TableReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  write_table(csv_path);
  return 0;
}
