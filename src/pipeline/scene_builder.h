// Turns a validated job into what the stages need: the simulator setup (sampled phyxels,
// materials, pins, colliders), the surfels, and the renderer's settings and camera.
#pragma once

#include <string>
#include <vector>

#include "job/job_spec.h"
#include "pipeline/resource_estimate.h"
#include "render/camera.h"
#include "render/render_settings.h"
#include "sim/simulation_setup.h"
#include "surface/surfels.h"

namespace pba {

struct ObjectSummary {
  std::string name;
  std::size_t phyxels = 0, surfels = 0, pinned = 0;
  double volume = 0, mass = 0;  // m^3 of the solid, kg = density * volume
};

struct Scene {
  SimulationSetup sim;
  Surfels surfels;
  Surfels static_surfels;  // box and sphere colliders: drawn every frame, never deformed
  std::vector<std::uint8_t> multi_surface;  // per object: 1 = surface = "multi"
  std::vector<ObjectSummary> objects;
  RenderSettings render;
  Camera camera;
};

// Samples every object (phyxels inside the solid, surfels on its surface). Bad meshes and
// objects too small for their spacing are InputErrors naming the object; so is a job whose
// estimated memory (frame buffers too when `render`) exceeds what is available
// (pipeline/resource_estimate.h), checked before anything is sampled. Without `surfels` no
// surface is sampled (a run that neither renders nor exports it): Scene::surfels, static_surfels
// and every ObjectSummary::surfels stay empty / 0.
Scene build_scene(const JobSpec& job, bool render = true, bool surfels = true);
// Each object's volume, area and spacings (meshes are loaded and checked), without sampling:
// what the memory estimate and validate's estimate of a huge job start from.
std::vector<ObjectExtent> object_extents(const JobSpec& job);

// The renderer's settings and camera from the job. `ground_y` places the ground when no plane
// collider faces up: lowest_rest_y(scene.sim), which the simulation cache keeps, so a render
// from the cache needs no sampling.
void set_render_view(const JobSpec& job, double ground_y, RenderSettings& rs, Camera& camera);
double lowest_rest_y(const SimulationSetup& sim);

}  // namespace pba
