// What the simulator is built from: sampled bodies, materials, colliders, settings. The
// pipeline fills it from a job; tests fill it directly.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sim/colliders.h"
#include "sim/phyxels.h"
#include "sim/rest_state.h"
#include "sim/thermal_params.h"

namespace pba {

struct BodySetup {
  std::string name;
  std::vector<Vec3> rest;            // phyxel rest positions (world space)
  std::vector<Vec3> velocity;        // initial velocities (empty = zero)
  std::vector<std::uint8_t> pinned;  // empty = none
  std::vector<double> volume;        // m^3 each phyxel stands for (empty = solid_volume / n)
  double solid_volume = 0;           // m^3 of the sampled solid: masses sum to density * volume
  MaterialParams material;
  int neighbors = 16;
  std::optional<ThermalParams> thermal;  // absent = no heat (insulated, fixed temperature)
  std::optional<MeltingParams> melting;  // absent = never melts
  ClampGhosts ghosts;                    // body-local indices (sim/clamp_mirror.h); empty = none
};

struct SimulationSetup {
  std::vector<BodySetup> bodies;
  std::vector<Collider> colliders;
  Vec3 gravity = Vec3(0, -9.81, 0);
  double time_step = 0;  // s; 0 = automatic; larger than the stable step = subdivided
  double cfl = 0.5;
  double contact_friction = 0.5;  // between different bodies
  RestStateSettings rest;
  // Heat exchange (used only when a body has thermal parameters).
  double air_temperature = 293.15;  // K
  double air_heat_transfer = 10.0;  // W/(m^2 K)
  std::vector<ColliderHeat> collider_heat;
  // false: a heat step every substep (what the lumped steps of sim/heat.h are tested against).
  bool lump_heat = true;
};

}  // namespace pba
