// Strain-rate (Kelvin-Voigt) damping, integrated implicitly: after the elastic velocity update
// v*, solve (M + dt K_v) v = M v* by preconditioned conjugate gradients, where K_v is the
// viscous operator at the current deformation. Rigid motion has zero strain rate, so it is not
// damped; an explicit viscous step would need dt ~ h^2 / (damping c^2), far below the CFL step.
#pragma once

#include <span>
#include <vector>

#include "sim/internal_forces.h"

namespace pba {

struct DampingSolve {
  int iterations = 0;
};

class ImplicitDamping {
 public:
  explicit ImplicitDamping(const Phyxels& p, double tolerance = 1e-2, int max_iterations = 200);
  DampingSolve apply(InternalForces& forces, const Phyxels& p, double dt, std::span<Vec3> velocity);
  std::size_t state_bytes() const;  // capacity of the CG vectors

 private:
  void apply_operator(InternalForces& forces, const Phyxels& p, double dt, std::span<const Vec3> x,
                      std::span<Vec3> out);
  double tolerance_;
  double total_mass_;  // masses are fixed for the whole run
  int max_iterations_;
  std::vector<Vec3> r_, z_, d_, ad_, tmp_;
};

}  // namespace pba
