// Cost of the heat and liquid stages per phyxel-step on the wax bunny job
// (render_jobs/wax_bunny.toml): once solid (as the job starts) and once fully liquid (the same
// bunny started above its melting range), with 1 and 2 OpenMP threads. Prints seconds per
// phyxel-step of every stage the simulator reports. Usage: heat_bench [steps]
#include <omp.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "job/job_parser.h"
#include "pipeline/scene_builder.h"
#include "sim/simulator.h"

int main(int argc, char** argv) {
  const int steps = argc > 1 ? std::atoi(argv[1]) : 200;
  const std::string path = std::string(PBA_SOURCE_DIR) + "/render_jobs/wax_bunny.toml";
  std::printf("%-7s %-7s %8s %12s  stage: ns per phyxel-step\n", "phase", "threads", "phyxels",
              "phyxel-steps");
  for (const bool liquid : {false, true}) {
    for (const int threads : {1}) {
      omp_set_num_threads(threads);
      pba::JobSpec job = pba::load_job(path);
      if (liquid) job.objects[0].material.heat->temperature = 335.0;
      pba::Scene scene = pba::build_scene(job);
      pba::Simulator sim(scene.sim);
      const double dt = sim.time_step();
      for (int k = 0; k < steps; ++k) sim.step(dt);
      const double ps = static_cast<double>(sim.phyxels().size()) * steps;
      std::printf("%-7s %-7d %8zu %12.0f ", liquid ? "liquid" : "solid", threads,
                  sim.phyxels().size(), ps);
      double total = 0;
      for (const auto& [stage, sec] : sim.stage_seconds()) {
        if (stage == "time_step") continue;
        std::printf(" %s %.0f", stage.c_str(), 1e9 * sec / ps);
        total += sec;
      }
      std::printf(
          "  | total %.0f ns (%.2f M phyxel-steps/s); heat steps %zu, substeps %zu, list rebuilds "
          "%zu, "
          "damping CG iterations %zu\n",
          1e9 * total / ps, ps / total / 1e6, sim.heat()->steps(), sim.heat()->diffusion_substeps(),
          sim.sph_neighbors()->rebuilds(), sim.damping_iterations());
    }
  }
  return 0;
}
