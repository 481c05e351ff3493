// `pba validate`: what a job will be (objects, neighbourhoods, time step, stages) and what its
// run will cost. A job of more than kValidateSample phyxels is not sampled at full size (that
// alone can take many minutes): validate samples it at a spacing larger by s = cbrt(phyxels /
// kValidateSample), so in bounded time, and scales what it measured: counts by s^3 (s^2 for
// surfels), the time step by 1/s (the CFL and the stiffness limit both scale with the spacing).
#include <omp.h>

#include <cmath>
#include <sstream>

#include "pipeline/resource_estimate.h"
#include "pipeline/run_estimate.h"
#include "pipeline/run_job.h"
#include "pipeline/scene_builder.h"
#include "util/error.h"

namespace pba {

namespace {

constexpr double kValidateSample = 50000;  // phyxels

// The job with every spacing times `s`.
JobSpec coarsened(const JobSpec& job, double s) {
  JobSpec c = job;
  for (ObjectSpec& o : c.objects) {
    if (o.surfel_spacing > 0) o.surfel_spacing *= s;
    o.phyxel_spacing *= s;
  }
  return c;
}

}  // namespace

std::string describe_job(const JobSpec& job) {
  double phyxels = 0;
  const std::vector<ObjectExtent> extents = object_extents(job);
  for (const ObjectExtent& e : extents) phyxels += e.volume / std::pow(e.phyxel_spacing, 3);
  // A huge job: refused here if it would not fit, else sampled coarser.
  const double s = std::max(1.0, std::cbrt(phyxels / kValidateSample));
  if (s > 1)
    check_memory(
        estimate_resources(extents, job.render.width, job.render.height * job.render.samples, true),
        available_memory(true), job.path);
  Scene scene;
  try {
    scene = build_scene(s > 1 ? coarsened(job, s) : job);
  } catch (const InputError& e) {
    if (s == 1) throw;
    throw InputError(std::string(e.what()) + " (in validate's sample of this job at " +
                     std::to_string(s) + " times the spacing)");
  }
  Simulator sim(scene.sim);
  const double s2 = s * s, s3 = s2 * s;
  const auto count = [&](std::size_t n, double scale) {
    std::ostringstream c;
    if (s > 1 && n > 0) c << "about ";
    c << std::llround(static_cast<double>(n) * scale);
    return c.str();
  };
  std::ostringstream o;
  o << job.path << ": valid\n";
  if (s > 1)
    o << "  about " << std::llround(phyxels)
      << " phyxels: not sampled in full; the counts and the time step below are scaled from a "
         "sample at "
      << s << " times the spacing\n";
  for (std::size_t b = 0; b < scene.objects.size(); ++b) {
    const ObjectSummary& m = scene.objects[b];
    o << "  object '" << m.name << "': " << count(m.phyxels, s3) << " phyxels ("
      << count(m.pinned, s3) << " pinned), " << count(m.surfels, s2) << " surfels, volume "
      << m.volume << " m^3, mass " << m.mass << " kg\n";
  }
  const RestStateReport& r = sim.rest_report();
  o << "  neighbours per phyxel: mean " << r.neighbors_mean << ", min " << r.neighbors_min
    << ", max " << r.neighbors_max << "\n";
  if (r.grown) o << "  " << r.grown << " phyxels needed a larger support for a well-posed fit\n";
  if (r.regularized)
    o << "  " << r.regularized
      << " phyxels have coplanar or collinear neighbours (thin parts): regularised MLS fit\n";
  const double frame_dt = 1.0 / job.render.fps;
  // A fixed time_step is kept (unless it is above the scaled stable step).
  const double cfl_dt = sim.cfl_time_step() / s;
  const double dt =
      job.simulation.time_step > 0 ? std::min(job.simulation.time_step, cfl_dt) : cfl_dt;
  const long substeps = static_cast<long>(std::ceil(frame_dt / dt - 1e-9));
  o << "  time step " << dt << " s (CFL limit " << cfl_dt << " s), " << substeps
    << " substeps per frame, " << job.frame_count() << " frames\n";
  o << "  stages:";
  for (const std::string& st : sim.stage_names()) o << " " << st;
  o << "\n";
  const RunEstimate e = estimate_run(static_cast<std::size_t>(sim.phyxels().size() * s3),
                                     substeps * (job.frame_count() - 1), omp_get_max_threads(),
                                     static_cast<std::size_t>(sim.state_bytes() * s3));
  o << "  estimate: " << e.str() << "\n";
  if (e.seconds > 3600)
    o << "warning: the simulation alone is estimated at " << format_duration(e.seconds)
      << " (over an hour): a coarser phyxel_spacing or a shorter duration is faster\n";
  return o.str();
}

}  // namespace pba
