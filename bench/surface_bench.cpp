// Seconds per output frame of the multi-representation surface update, split into
// displacement (including re-binding), projection + blend, and resampling, for a sphere of
// about 10k phyxels and 100k or 200k surfels:
//   - "elastic": a smooth non-affine wobble (no topological change: the common case);
//   - "split": the sphere pulled apart into two halves over the frames (heavy resampling).
// Wall seconds per part; cpu = process CPU seconds (all threads) per frame, which is what
// a loaded machine distorts least. Usage: surface_bench [threads]   (default 2)
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>

#include "job/job_parser.h"
#include "pipeline/scene_builder.h"
#include "sim/simulator.h"
#include "surface/multi_surface.h"

namespace {

using namespace pba;

Scene sphere_scene(double surfel_spacing) {
  const std::string text =
      "[simulation]\nduration = 1.0\ngravity = [0.0, 0.0, 0.0]\n[[object]]\nshape = \"sphere\"\n"
      "size = [0.25]\nphyxel_spacing = 0.0185\nsurfel_spacing = " +
      std::to_string(surfel_spacing) + "\n";
  return build_scene(parse_job(text, "bench.toml"));
}

void run(const char* label, double surfel_spacing, bool split) {
  const Scene scene = sphere_scene(surfel_spacing);
  Simulator sim(scene.sim);
  MultiSurface surface(sim.phyxels(), sim.body_begin(), scene.surfels, {1});
  const int frames = 8;
  double disp = 0, proj = 0, res = 0, total = 0, cpu = 0;
  std::size_t created = 0;
  for (int k = 1; k <= frames; ++k) {
    Phyxels& p = sim.mutable_phyxels();
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3& x = p.rest[i];
      if (split)
        p.position[i] = x + Vec3((x.x() > 0 ? 1 : -1) * 0.1 * k / frames, 0, 0);
      else
        p.position[i] =
            x + 0.02 * std::sin(0.7 * k) * Vec3(std::sin(8 * x.y()), 0, std::cos(8 * x.x()));
    }
    const std::vector<Mat3> f = sim.deformation_gradients();
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    surface.update(sim.phyxels(), f);
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cpu += static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    const SurfaceUpdateStats& s = surface.last_stats();
    disp += s.displacement_s, proj += s.projection_s, res += s.resampling_s;
    created += s.resample.created + s.resample.seeded;
  }
  std::printf(
      "%-8s phyxels %6zu surfels %7zu -> %7zu | s/frame: displacement %.3f  projection+blend %.3f"
      "  resampling %.3f  total %.3f (cpu %.3f) | created/frame %zu\n",
      label, sim.phyxels().size(), scene.surfels.size(), surface.surfels().size(), disp / frames,
      proj / frames, res / frames, total / frames, cpu / frames, created / frames);
}

}  // namespace

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::atoi(argv[1]) : 2;
  omp_set_num_threads(threads);
  std::printf("threads %d\n", threads);
  for (double spacing : {0.0028, 0.002}) {
    run("elastic", spacing, false);
    run("split", spacing, true);
  }
}
