// The material of one body, as the job file gives it and the simulator uses it: the parser
// fills this struct (MaterialSpec in job/job_spec.h derives from it), the scene builder hands it
// to the simulator unchanged, and the simulator keeps one read-only table of them (one per body)
// that its stages view. The defaults below are therefore the job file's defaults
// (docs/job-format.md). No Eigen here, so that the job layer can include it.
#pragma once

#include <cmath>
#include <optional>
#include <vector>

#include "sim/elastic_model.h"

namespace pba {

// [object.material.plasticity]: strain-state plasticity (src/sim/plasticity.h).
struct PlasticityParams {
  double yield = 0.01;  // |dev eps_e|_F above which the material flows, >= 0
  double creep = 20.0;  // 1/s, rate at which the excess over yield turns plastic, > 0
  double max = 0.5;     // bound on |eps_p|_F, > 0
  double flow = 0.0;    // plastic strain growth that rebases the body, [0, max); 0 = never
};

// [object.material]; Lamé parameters derived on use.
struct MaterialParams {
  ElasticModel model = ElasticModel::StVK;     // "stvk" | "neo_hookean"
  double density = 1000.0;                     // kg/m^3, > 0
  double young = 1.0e7;                        // Pa, > 0
  double poisson = 0.3;                        // [0, 0.5)
  double volume_stiffness = 0.0;               // Pa, k_v of the volume term, >= 0; 0 = off
  double damping = 0.003;                      // s, Kelvin-Voigt retardation time, >= 0; 0 = off
  double hourglass = 0.0;                      // zero-energy-mode control (times E), >= 0; 0 = off
  std::optional<PlasticityParams> plasticity;  // absent = elastic

  double lambda() const { return young * poisson / ((1 + poisson) * (1 - 2 * poisson)); }
  double mu() const { return young / (2 * (1 + poisson)); }
  // Dilatational wave speed sqrt((lambda + 2 mu + k_v) / rho): what limits the explicit step.
  double wave_speed() const {
    return std::sqrt((lambda() + 2 * mu() + volume_stiffness) / density);
  }
};

// One material per body, indexed by Phyxels::body. The simulator owns the only table; stages
// keep a const reference to it (they must not outlive the simulator).
using MaterialTable = std::vector<MaterialParams>;

}  // namespace pba
