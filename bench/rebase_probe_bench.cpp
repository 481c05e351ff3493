// Reference updates of a job, one line per rebase: time, body, largest elastic strain before,
// largest carried strain after, det F range, support range, neighbour range, omega_max, and
// per output frame the stable step and the energy. For finding why a job's rebases misbehave.
//   build/bench/rebase_probe_bench JOB [end_s] [flow_override] [threads] [rebase_keep]
// flow_override < 0 (default) keeps the job's flow; otherwise sets every plastic object's flow.
// rebase_keep overrides RestStateSettings::rebase_keep (the rows a rebase may keep).
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "job/job_parser.h"
#include "pipeline/scene_builder.h"
#include "sim/simulator.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s JOB [end_s] [flow_override] [threads]\n", argv[0]);
    return 2;
  }
  const double end = argc > 2 ? std::atof(argv[2]) : 0.4;
  const double flow = argc > 3 ? std::atof(argv[3]) : -1.0;
  omp_set_num_threads(argc > 4 ? std::atoi(argv[4]) : 1);
  pba::JobSpec job = pba::load_job(argv[1]);
  pba::Scene scene = pba::build_scene(job, false);
  for (pba::BodySetup& b : scene.sim.bodies)
    if (flow >= 0 && b.material.plasticity) b.material.plasticity->flow = flow;
  if (argc > 5) scene.sim.rest.rebase_keep = std::atof(argv[5]);
  pba::Simulator sim(scene.sim);
  const double fps = job.render.fps;
  std::size_t shown = 0;
  const auto t0 = std::chrono::steady_clock::now();
  std::printf("# dt0 %.3g s omega0 %.3g rad/s, %zu phyxels\n", sim.time_step(), sim.omega_max(),
              sim.phyxels().size());
  std::printf("# %8s %4s %9s %9s %7s %7s %9s %9s %4s %4s %9s\n", "t", "body", "elastic", "carried",
              "detmin", "detmax", "hmin", "hmax", "nmin", "nmax", "omega");
  std::printf(
      "#   (then: nearest rest edge, volume min, max relative to the start, rows rebuilt)\n");
  for (int frame = 1; frame / fps <= end + 1e-9; ++frame) {
    sim.advance_to(frame / fps);
    if (const pba::ReferenceUpdate* ref = sim.reference_update()) {
      for (; shown < ref->records().size(); ++shown) {
        const pba::RebaseRecord& r = ref->records()[shown];
        std::printf(
            "  %8.5f %4zu %9.3g %9.3g %7.3f %7.3f %9.3g %9.3g %4zu %4zu %9.3g %9.3g %7.3f %7.3f"
            " %6zu\n",
            r.time, r.body, r.elastic_before, r.carried, r.det_min, r.det_max, r.support_min,
            r.support_max, r.neighbors_min, r.neighbors_max, r.omega_max, r.nearest_min,
            r.volume_min, r.volume_max, r.rows_rebuilt);
      }
    }
    const pba::EnergyReport e = sim.energy();
    std::printf(
        "frame %3d t %.4f dt %.3g omega %.3g substeps %zu E_kin %.4g E_el %.4g E_vol %.4g "
        "E_hg %.4g wall %.1f s\n",
        frame, sim.time(), sim.time_step(), sim.omega_max(), sim.substeps(), e.kinetic,
        e.internal.elastic, e.internal.volume, e.internal.hourglass,
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    std::fflush(stdout);
  }
  for (const auto& [name, s] : sim.stage_seconds())
    std::printf("stage %-18s %8.2f s\n", name.c_str(), s);
  return 0;
}
