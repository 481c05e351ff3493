// Turns the simulator's state at an output frame into the renderer's plain splat frame:
// surfels deformed by the displacement approach (and the multi-representation surface of the
// objects that chose it), or phyxel spheres coloured by a scalar.
#pragma once

#include <string>

#include "job/job_spec.h"
#include "render/splat_frame.h"
#include "sim/simulator.h"
#include "surface/multi_surface.h"
#include "surface/origin_gradient.h"
#include "surface/surfel_deformer.h"

namespace pba {

class FrameBuilder {
 public:
  // `static_surfels` (collider surfaces) are appended to every frame unchanged. Objects with
  // `multi_surface[body] != 0` get the multi-representation surface (its splat count changes
  // from frame to frame); the others follow the displacement field.
  FrameBuilder(const Simulator& sim, const Surfels& surfels, const Surfels& static_surfels,
               const RenderSpec& render, const std::vector<Vec3d>& object_colors,
               const std::vector<std::uint8_t>& multi_surface = {});
  // `gradients` = sim.deformation_gradients() for the current state.
  SplatFrame build(const Simulator& sim, const std::vector<Mat3>& gradients);
  // The object index of each splat of the last frame built, in its order; kStaticBody for the
  // collider surfels (the surfel export's `body` property).
  static constexpr std::uint16_t kStaticBody = 65535;
  std::vector<std::uint16_t> splat_bodies() const;
  // What it carries from frame to frame (sim/state_archive.h): the multi surface's state; the
  // displacement surfels follow the phyxels alone.
  template <class A>
  void state(A& a) {
    if (multi_) a(*multi_);
  }

 private:
  void append_static(SplatFrame& frame) const;

  const Surfels* surfels_;  // displaced surfels: all, or those of the displacement objects
  Surfels displaced_only_;  // owned subset when some objects use the multi surface
  const Surfels& static_surfels_;
  RenderSpec render_;
  std::vector<Color> object_colors_;
  double cold_ = 0, hot_ = 1;  // temperature colour range (K): the job's coldest and hottest
  std::unique_ptr<SurfelDeformer> deformer_;  // only for the surfel view
  DeformedSurfels deformed_;
  std::unique_ptr<MultiSurface> multi_;  // only if an object chose surface = "multi"
  std::vector<Mat3> liquid_gradients_;   // melting jobs: F blended towards I by liquid fraction
  std::vector<Mat3> origin_gradients_;   // after a reference update: F relative to the origin
  // Flowing (plastic, non-melting) bodies: F against the origin measured directly, not F G.
  std::unique_ptr<OriginGradient> origin_fit_;
  std::vector<std::uint8_t> fit_bodies_;  // one flag per body: rebased and fitted directly
  std::vector<Mat3> fitted_gradients_;
};

// Each object's colour, in job order (FrameBuilder's `object_colors`).
std::vector<Vec3d> object_colors(const JobSpec& job);

// Blue-white-red map of t in [0, 1] for scalar views.
Color diverging_color(double t);

}  // namespace pba
