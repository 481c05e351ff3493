// Turns the simulator's state at an output frame into the renderer's plain splat frame:
// surfels deformed by the displacement approach, or phyxel spheres coloured by a scalar.
#pragma once

#include <string>

#include "job/job_spec.h"
#include "render/splat_frame.h"
#include "sim/simulator.h"
#include "surface/surfel_deformer.h"

namespace pba {

class FrameBuilder {
 public:
  // `static_surfels` (collider surfaces) are appended to every frame unchanged.
  FrameBuilder(const Simulator& sim, const Surfels& surfels, const Surfels& static_surfels,
               const RenderSpec& render, const std::vector<Vec3d>& object_colors);
  // `gradients` = sim.deformation_gradients() for the current state.
  SplatFrame build(const Simulator& sim, const std::vector<Mat3>& gradients);

 private:
  void append_static(SplatFrame& frame) const;

  const Surfels& surfels_;
  const Surfels& static_surfels_;
  RenderSpec render_;
  std::vector<Color> object_colors_;
  double cold_ = 0, hot_ = 1;  // temperature colour range (K): the job's coldest and hottest
  std::unique_ptr<SurfelDeformer> deformer_;  // only for the surfel view
  DeformedSurfels deformed_;
  std::vector<Mat3> liquid_gradients_;  // melting jobs: F blended towards I by liquid fraction
};

// Blue-white-red map of t in [0, 1] for scalar views.
Color diverging_color(double t);

}  // namespace pba
