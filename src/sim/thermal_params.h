// Thermal and melting parameters of a body, in SI units: [object.material.heat] and
// [object.material.melting] as the parser fills them (job/job_spec.h) and the simulator takes
// them, so these defaults are the job file's (docs/job-format.md).
#pragma once

#include <cstddef>

namespace pba {

struct ThermalParams {
  double conductivity = 0.25;   // k, W/(m K), >= 0
  double heat_capacity = 2500;  // c_p, J/(kg K), > 0
  double temperature = 293.15;  // K, initial temperature of the body, > 0
};

// Across [start, end] the liquid fraction phi rises linearly from 0 to 1. Solid -> liquid:
// E (with k_v and hourglass) is scaled by 1 - phi (1 - liquid_stiffness); the SPH pressure
// and viscosity forces of the liquid phase are weighted by phi (sim/fluid_forces.h).
struct MeltingParams {
  double start = 323.15;          // K, > 0
  double end = 333.15;            // K, > start
  double liquid_stiffness = 0.0;  // fraction of E left in the liquid, [0, 1]
  double viscosity = 10.0;        // Pa s, dynamic viscosity of the liquid, >= 0
  double bulk_modulus = 0.0;  // Pa, of the weakly compressible liquid, >= 0; 0 = lambda + 2 mu / 3

  double liquid_fraction(double t) const {
    const double x = (t - start) / (end - start);
    return x <= 0 ? 0.0 : x >= 1 ? 1.0 : x;
  }
};

// A collider that exchanges heat: index into SimulationSetup::colliders.
struct ColliderHeat {
  std::size_t collider = 0;
  double temperature = 293.15;    // K
  double heat_transfer = 1000.0;  // W/(m^2 K), contact conductance
};

}  // namespace pba
