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
  // The default stopping point: |r|_M^-1 <= kTolerance |v - v*|_M, i.e. the velocity error at
  // most this fraction of the damping correction in the kinetic-energy norm (see apply;
  // tests/sim/damping_decay_test.cpp measures what it costs in dissipated energy).
  static constexpr double kTolerance = 1e-1;
  // warm_start: start from the last solves' corrections (see apply); false = from v*.
  // extrapolate (with warm_start): from their linear extrapolation; false = the last one.
  explicit ImplicitDamping(const Phyxels& p, double tolerance = kTolerance,
                           int max_iterations = 200, bool warm_start = true,
                           bool extrapolate = true);
  // `contact` (empty = none): per phyxel, the outward normal of a collider it touches, or zero;
  // the normal velocity of those phyxels is held as it is (filtered CG, Baraff & Witkin 1998).
  DampingSolve apply(InternalForces& forces, const Phyxels& p, double dt, std::span<Vec3> velocity,
                     std::span<const Vec3> contact = {});
  std::size_t state_bytes() const;  // capacity of the CG vectors

  // Its evolving state (sim/state_archive.h): the warm start and its extrapolation.
  template <class A>
  void state(A& a) {
    a(delta_, last_delta_, body_held_, warm_start_, solves_);
  }

 private:
  double apply_operator(InternalForces& forces, const Phyxels& p, double dt,
                        std::span<const Vec3> x, std::span<Vec3> out);
  void remove_rigid_part(const Phyxels& p, std::span<const Vec3> contact);
  double tolerance_;
  double total_mass_;  // masses are fixed for the whole run
  int max_iterations_;
  std::vector<Vec3> r_, d_, ad_;
  std::vector<Vec3> delta_;       // v - v* of the last solve: the next one's first guess
  std::vector<Vec3> last_delta_;  // the one of the solve before (extrapolation only)
  std::vector<std::uint8_t> body_pinned_;
  std::vector<std::uint8_t> body_held_;  // pinned, or touching a collider in this solve
  bool warm_start_, extrapolate_;
  std::size_t solves_ = 0;
};

}  // namespace pba
