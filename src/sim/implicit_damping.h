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
  // warm_start: start from the last solve's correction (see apply); false = from v*.
  explicit ImplicitDamping(const Phyxels& p, double tolerance = 1e-2, int max_iterations = 200,
                           bool warm_start = true);
  // `contact` (empty = none): per phyxel, the outward normal of a collider it touches, or zero;
  // the normal velocity of those phyxels is held as it is (filtered CG, Baraff & Witkin 1998).
  DampingSolve apply(InternalForces& forces, const Phyxels& p, double dt, std::span<Vec3> velocity,
                     std::span<const Vec3> contact = {});
  std::size_t state_bytes() const;  // capacity of the CG vectors

  // Its evolving state (sim/state_archive.h): the warm start.
  template <class A>
  void state(A& a) {
    a(delta_, y_, body_held_, warm_start_, solves_);
  }

 private:
  void apply_operator(InternalForces& forces, const Phyxels& p, double dt, std::span<const Vec3> x,
                      std::span<Vec3> out);
  void remove_rigid_part(const Phyxels& p, std::span<const Vec3> contact);
  double norm(const Phyxels& p, std::span<const Vec3> r) const;  // sqrt(r^T M^-1 r)
  double tolerance_;
  double total_mass_;  // masses are fixed for the whole run
  int max_iterations_;
  std::vector<Vec3> r_, z_, d_, ad_, tmp_;
  std::vector<Vec3> delta_;  // v - v* of the last solve: the next one's first guess
  std::vector<Vec3> y_;      // A delta_ (estimated between exact references)
  std::vector<std::uint8_t> body_pinned_;
  std::vector<std::uint8_t> body_held_;  // pinned, or touching a collider in this solve
  bool warm_start_;
  std::size_t solves_ = 0;
};

}  // namespace pba
