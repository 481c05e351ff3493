// How a default object comes to rest against its damping (docs/stability.md, "The default
// damping"): bench/jobs/default_cube.toml, upright and turned (35, 20, 50 degrees), through
// parse_job -> build_scene -> Simulator, once per damping value. Per run, sampled at 240 Hz:
//   bounces: maxima of the centre of mass's height more than 1 mm above where it ends;
//   ringing: the largest kinetic energy in [0.5, 1], [1, 1.5] and [1.5, 2] s, relative to the
//            energy of the fall m g h (1 = the impact's energy is still all motion);
//   rest:    the time after which the kinetic energy stays below 1e-4 m g h;
//   cost:    substeps, damping-solve iterations and CPU seconds (one thread by default).
// Usage: rest_bench [--damping 0,0.001,0.003,0.02] [--threads N]
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <sstream>
#include <string>
#include <vector>

#include "job/job_parser.h"
#include "pipeline/scene_builder.h"
#include "sim/simulator.h"

namespace pba {
namespace {

struct Row {
  double damping = 0;
  bool turned = false;
  int bounces = 0;
  double ringing[3] = {0, 0, 0};
  double rest = INFINITY;
  std::size_t substeps = 0, iterations = 0;
  double cpu_s = 0;
};

Row run(double damping, bool turned) {
  const std::clock_t c0 = std::clock();
  std::vector<Override> set = {
      parse_set_option("object[0].material.damping=" + std::to_string(damping))};
  if (turned) set.push_back(parse_set_option("object[0].rotation=[35.0, 20.0, 50.0]"));
  const JobSpec job = load_job(std::string(PBA_SOURCE_DIR) + "/bench/jobs/default_cube.toml", set);
  Simulator sim(build_scene(job, false).sim);
  const Phyxels& p = sim.phyxels();
  double mass = 0, y0 = 0;
  for (std::size_t i = 0; i < p.size(); ++i) mass += p.mass[i], y0 += p.mass[i] * p.position[i].y();
  y0 /= mass;
  const double fall = mass * 9.81 * (y0 - 0.05);  // the centre ends about half a side up
  std::vector<double> height, kinetic;
  const int samples = static_cast<int>(job.simulation.duration * 240);
  for (int k = 1; k <= samples; ++k) {
    sim.advance_to(k / 240.0);
    double y = 0, e = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      y += p.mass[i] * p.position[i].y();
      e += 0.5 * p.mass[i] * p.velocity[i].squaredNorm();
    }
    height.push_back(y / mass);
    kinetic.push_back(e / fall);
  }
  Row r;
  r.damping = damping;
  r.turned = turned;
  const double end = height.back();
  for (std::size_t k = 1; k + 1 < height.size(); ++k)
    if (height[k] > height[k - 1] && height[k] >= height[k + 1] && height[k] > end + 1e-3 &&
        k > 0.1 * 240)  // after the fall's start
      ++r.bounces;
  for (std::size_t k = 0; k < kinetic.size(); ++k) {
    const double t = (k + 1) / 240.0;
    if (t >= 0.5)
      r.ringing[std::min(2, static_cast<int>((t - 0.5) / 0.5))] =
          std::max(r.ringing[std::min(2, static_cast<int>((t - 0.5) / 0.5))], kinetic[k]);
  }
  for (std::size_t k = kinetic.size(); k-- > 0;) {
    if (kinetic[k] >= 1e-4) break;
    r.rest = k / 240.0;
  }
  r.substeps = sim.substeps();
  r.iterations = sim.damping_iterations();
  r.cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  return r;
}

}  // namespace
}  // namespace pba

int main(int argc, char** argv) {
  std::vector<double> damping = {0, 0.001, 0.003, 0.02};
  int threads = 1;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--threads")) {
      threads = std::atoi(argv[i + 1]);
    } else if (!std::strcmp(argv[i], "--damping")) {
      damping.clear();
      std::stringstream s(argv[i + 1]);
      for (std::string v; std::getline(s, v, ',');) damping.push_back(std::stod(v));
    }
  }
  omp_set_num_threads(threads);
  std::printf(
      "| damping (s) | start | bounces | ringing 0.5-1 s | 1-1.5 s | 1.5-2 s | at rest after (s) "
      "| substeps | CG iterations | CPU (s) |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (double d : damping)
    for (bool turned : {false, true}) {
      const pba::Row r = pba::run(d, turned);
      char rest[32];
      if (std::isfinite(r.rest))
        std::snprintf(rest, sizeof rest, "%.2f", r.rest);
      else
        std::snprintf(rest, sizeof rest, "not in 2 s");
      std::printf("| %g | %s | %d | %.2g | %.2g | %.2g | %s | %zu | %zu | %.1f |\n", r.damping,
                  r.turned ? "turned" : "upright", r.bounces, r.ringing[0], r.ringing[1],
                  r.ringing[2], rest, r.substeps, r.iterations, r.cpu_s);
      std::fflush(stdout);
    }
}
