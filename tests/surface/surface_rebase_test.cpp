// Surfels of a plastic body through many reference updates (surface/origin_gradient.h): a bar is
// bent in steps, each step with a little particle noise, and rebased after each; its surfels
// must lie on the bent bar and point along its bent normals, as after one smooth bend. Before,
// they followed F G, a product of one noisy MLS fit per rebase, and crumpled where it bent.
#include <gtest/gtest.h>

#include <omp.h>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "pipeline/frame_builder.h"
#include "surface_test_util.h"

namespace pba {
namespace {

const char* kPlasticBar = R"(
[[object]]
shape = "box"
size = [0.3, 0.04, 0.06]
phyxel_spacing = 0.01
[object.material]
young = 2.0e5
hourglass = 0.1
[object.material.plasticity]
yield = 0.004
creep = 60.0
max = 0.3
flow = 0.05
)";

// Bends the bar about the z axis with radius r (centre of curvature above it, at y = r).
Vec3 bend(const Vec3& x, double r) {
  const double theta = x.x() / r, rho = r - x.y();
  return Vec3(rho * std::sin(theta), r - rho * std::cos(theta), x.z());
}
Vec3 bend_normal(const Vec3& x, const Vec3& n, double r) {
  const double theta = x.x() / r, c = std::cos(theta), s = std::sin(theta);
  return Vec3(c * n.x() - s * n.y(), s * n.x() + c * n.y(), n.z());
}

// Deterministic noise in [-1, 1] for phyxel i at step k (no library RNG: same on every platform).
double noise(std::size_t i, int k, int axis) {
  std::uint64_t h = (i * 0x9E3779B97F4A7C15ull) ^ ((k * 3 + axis + 1) * 0xBF58476D1CE4E5B9ull);
  h ^= h >> 31, h *= 0x94D049BB133111EBull, h ^= h >> 29;
  return static_cast<double>(h >> 11) / static_cast<double>(1ull << 52) - 1.0;
}

struct SurfaceError {
  double position_max = 0, position_rms = 0;  // m
  double angle_max = 0, angle_rms = 0;        // rad
};

SurfaceError error(const SplatFrame& frame, const Surfels& rest, double r) {
  SurfaceError e;
  for (std::size_t s = 0; s < rest.size(); ++s) {
    const Vec3 c(frame.centers[s].x, frame.centers[s].y, frame.centers[s].z);
    const glm::vec3 nf = glm::cross(frame.axis_u[s], frame.axis_v[s]);
    const Vec3 n = Vec3(nf.x, nf.y, nf.z).normalized();
    const Vec3 want =
        bend_normal(rest.center[s], rest.axis_u[s].cross(rest.axis_v[s]).normalized(), r);
    const double d = (c - bend(rest.center[s], r)).norm();
    const double a = std::acos(std::clamp(n.dot(want), -1.0, 1.0));
    e.position_max = std::max(e.position_max, d), e.position_rms += d * d;
    e.angle_max = std::max(e.angle_max, a), e.angle_rms += a * a;
  }
  e.position_rms = std::sqrt(e.position_rms / rest.size());
  e.angle_rms = std::sqrt(e.angle_rms / rest.size());
  return e;
}

TEST(SurfaceRebase, BentBarStaysSmoothThroughManyRebases) {
  const Scene scene = test::scene_from(kPlasticBar);
  Simulator sim(scene.sim);
  RenderSpec render;
  FrameBuilder builder(sim, scene.surfels, scene.static_surfels, render, {{0.7, 0.7, 0.7}});
  const std::vector<Vec3> origin = sim.phyxels().rest;
  const SurfelDeformer before(sim.phyxels(), sim.body_begin(), scene.surfels);  // the old path
  const double spacing = 0.01, amplitude = 0.15 * spacing, r_final = 0.3;
  const int steps = 20;
  for (int k = 1; k <= steps; ++k) {
    const double r = r_final * steps / k;
    Phyxels& p = sim.mutable_phyxels();
    for (std::size_t i = 0; i < p.size(); ++i)
      p.position[i] =
          bend(origin[i], r) + amplitude * Vec3(noise(i, k, 0), noise(i, k, 1), noise(i, k, 2));
    sim.rebase_bodies({1});
  }
  ASSERT_NE(sim.reference_update(), nullptr);
  ASSERT_EQ(sim.reference_update()->rebases(), static_cast<std::size_t>(steps));
  // The last rebase left the noise of step `steps` in the rest state: the bar is at rest there.
  const std::vector<Mat3> f = sim.deformation_gradients();
  const SplatFrame frame = builder.build(sim, f);
  const SurfaceError e = error(frame, scene.surfels, r_final);
  // The fit gathers per phyxel: any thread count gives the same frame, bit for bit.
  const int threads = omp_get_max_threads();
  omp_set_num_threads(3);
  const SplatFrame frame3 = builder.build(sim, f);
  omp_set_num_threads(threads);
  EXPECT_EQ(frame.centers, frame3.centers);
  EXPECT_EQ(frame.axis_u, frame3.axis_u);
  EXPECT_EQ(frame.axis_v, frame3.axis_v);

  // The same state with the surfels carried by F G (the method before).
  DeformedSurfels old;
  before.deform(sim.phyxels(), origin, sim.reference_update()->origin_gradients(f), scene.surfels,
                old);
  SplatFrame old_frame;
  for (std::size_t s = 0; s < old.center.size(); ++s) {
    const auto g = [](const Vec3& v) { return glm::vec3(v.x(), v.y(), v.z()); };
    old_frame.centers.push_back(g(old.center[s]));
    old_frame.axis_u.push_back(g(old.axis_u[s]));
    old_frame.axis_v.push_back(g(old.axis_v[s]));
  }
  const SurfaceError o = error(old_frame, scene.surfels, r_final);
  std::printf(
      "direct fit: position max %.2e rms %.2e m, normal max %.3f rms %.4f rad\n"
      "F G:        position max %.2e rms %.2e m, normal max %.3f rms %.4f rad\n",
      e.position_max, e.position_rms, e.angle_max, e.angle_rms, o.position_max, o.position_rms,
      o.angle_max, o.angle_rms);
  // The noise of the last step alone (0.15 spacings) moves surfels by about that much. Measured
  // with the direct fit: 2.2e-3 m, normals 0.094 rad max, 0.029 rms; with F G 6.2e-3 m, 0.38 rad
  // max, 0.081 rms (the error grows with the number of rebases).
  EXPECT_LT(e.position_max, 0.35 * spacing);
  EXPECT_LT(e.angle_max, 0.15);
  EXPECT_LT(e.angle_rms, 0.045);
}

}  // namespace
}  // namespace pba
