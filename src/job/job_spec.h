// The parsed, validated job file as plain structs. The defaults written here (and, for the
// material, in sim/material.h and sim/thermal_params.h) are the one place defaults live;
// docs/job-format.md documents each key (unit, default, range).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sim/material.h"
#include "sim/thermal_params.h"
#include "util/error.h"
#include "util/render_limits.h"
#include "util/vec.h"

namespace pba {

struct SimulationSpec {
  double duration = 2.0;   // s of simulated time
  double time_step = 0.0;  // s; 0 = automatic from the CFL condition
  double cfl = 0.5;        // fraction of the CFL limit, (0, 1]
  Vec3d gravity = {0.0, -9.81, 0.0};
  std::uint64_t seed = 7;
  double air_temperature = 293.15;  // K, ambient temperature for heat exchange
  double air_heat_transfer = 10.0;  // W/(m^2 K), exchange coefficient with the air, >= 0
  double contact_friction = 0.5;    // Coulomb coefficient between different objects, >= 0
};

// [object.material]: the numeric material is the simulator's own struct (sim/material.h, where
// its defaults are written), so the parser fills what the simulator reads; the heat and melting
// tables (sim/thermal_params.h) go to the body alongside it.
struct MaterialSpec : MaterialParams {
  // [object.material.heat]: present = the object has a temperature (the job then has heat).
  std::optional<ThermalParams> heat;
  // [object.material.melting]: present = the object melts across [start, end] (implies heat).
  std::optional<MeltingParams> melting;
};

enum class ShapeKind { Box, Sphere, Cylinder, Torus, Capsule, Mesh };

// Phyxels whose rest position lies in [min, max] stay fixed.
struct PinSpec {
  Vec3d min = {0, 0, 0};
  Vec3d max = {0, 0, 0};
  // "none", or the box face that is the clamp plane by its outward normal ("+x" ... "-z"): the
  // pinned phyxels become clamp ghosts mirroring the body through it (docs/physics.md).
  std::string mirror = "none";
};

// How an object's surface follows its phyxels (docs/physics.md): by the displacement field
// only, or the multi-representation surface that survives splitting, merging and melting.
enum class SurfaceKind { Displacement, Multi };

struct ObjectSpec {
  FileLoc loc;  // where the [[object]] table starts
  std::string name;
  ShapeKind shape = ShapeKind::Box;
  // box: full extents x,y,z; sphere: radius; cylinder: radius, height (along y);
  // torus: major radius, minor radius (in the xz plane); capsule: radius, height of the
  // cylindrical part (along y).
  std::vector<double> size = {0.1, 0.1, 0.1};
  std::string mesh;  // shape = mesh: path resolved relative to the job file (absolute here)
  FileLoc mesh_loc;  // where `mesh = "..."` is written (mesh errors name it)
  double scale = 1.0;
  Vec3d position = {0, 0, 0};          // m, centre
  Vec3d rotation = {0, 0, 0};          // degrees about x, then y, then z
  Vec3d velocity = {0, 0, 0};          // m/s
  Vec3d angular_velocity = {0, 0, 0};  // rad/s about the centre
  double phyxel_spacing = 0.02;        // m, > 0
  int neighbors = 16;                  // target neighbour count, [6, 64]
  double surfel_spacing = 0.0;         // m; 0 = automatic (phyxel_spacing / 3)
  SurfaceKind surface = SurfaceKind::Displacement;
  Vec3d color = {0.85, 0.55, 0.30};  // linear RGB in [0, 1]
  MaterialSpec material;
  std::vector<PinSpec> pins;
};

enum class ColliderKind { Plane, Box, Sphere };

struct ColliderSpec {
  FileLoc loc;
  ColliderKind type = ColliderKind::Plane;
  Vec3d point = {0, 0, 0};   // plane: a point on it
  Vec3d normal = {0, 1, 0};  // plane: outward normal (normalised by the parser)
  Vec3d min = {0, 0, 0};     // box: corners (solid obstacle)
  Vec3d max = {0, 0, 0};
  Vec3d center = {0, 0, 0};           // sphere
  double radius = 0.0;                // sphere, > 0
  double friction = 0.5;              // Coulomb coefficient, >= 0
  double restitution = 0.0;           // [0, 1]
  std::optional<double> temperature;  // K; absent = no heat exchange
  double heat_transfer = 1000.0;      // W/(m^2 K), contact conductance with phyxels, >= 0
};

struct CameraSpec {
  Vec3d position = {0.0, 0.6, 2.5};
  Vec3d target = {0.0, 0.3, 0.0};
  Vec3d up = {0.0, 1.0, 0.0};
  double fov = 40.0;  // vertical, degrees, (0, 180)
};

struct LightSpec {
  // Direction the light travels (normalised by the parser).
  Vec3d direction = {render_default::light_direction[0], render_default::light_direction[1],
                     render_default::light_direction[2]};
  Vec3d color = {render_default::light_color[0], render_default::light_color[1],
                 render_default::light_color[2]};
  double intensity = render_default::light_intensity;  // >= 0
};

enum class RenderView { Surfels, Phyxels };

struct RenderSpec {
  int width = render_default::width;    // px, [kMinImageSize, kMaxImageSize] (util/render_limits.h)
  int height = render_default::height;  // px, likewise
  int fps = 30;                         // [1, 240]
  Vec3d background = {render_default::background[0], render_default::background[1],
                      render_default::background[2]};  // linear RGB
  // Draw the first upward plane collider (or y = 0) as a ground.
  bool ground = render_default::ground;
  bool shadows = render_default::shadows;  // shadow map from the first light
  int samples = render_default::samples;   // supersampling: 1, 4 or 16 samples per pixel
  bool edge_antialiasing = true;           // coverage-based edge smoothing in the shading pass
  // Scales the shaded radiance before the filmic tone curve, > 0.
  double exposure = render_default::exposure;
  RenderView view = RenderView::Surfels;
  std::string phyxel_color =
      "object";  // phyxel view: object | strain | detJ | speed | plastic | temperature
};

struct OutputSpec {
  std::string video;           // path as written (relative to the working dir); empty = none
  std::string frames;          // PNG frame directory, as written; empty = none
  std::string codec = "h264";  // h264 (libx264, MP4) | ffv1 (lossless, MKV)
  int crf = 18;                // [0, 51]
  std::string preset = "medium";
};

struct JobSpec {
  std::string path;  // the job file as given
  SimulationSpec simulation;
  std::vector<ObjectSpec> objects;  // at least one
  std::vector<ColliderSpec> colliders;
  CameraSpec camera;
  std::vector<LightSpec> lights;  // empty in the file = one default light
  RenderSpec render;
  OutputSpec output;
  // Every key as read (after command-line overrides), job/job_keys.h: the cache's physics check.
  std::map<std::string, std::string> keys;

  // Number of output frames: round(duration * fps) + 1 (frame 0 is the initial state).
  int frame_count() const { return static_cast<int>(simulation.duration * render.fps + 0.5) + 1; }
};

}  // namespace pba
