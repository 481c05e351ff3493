// Strain-state plasticity (docs/method.md "Plasticity and flow"; O'Brien et al. 2002) in rate
// form. Each phyxel keeps a plastic Green strain eps_p (Phyxels::plastic_strain) and the stress
// comes from the elastic part eps_e = eps - eps_p (InternalForces). Per step dt:
//
//   d = dev(eps_e), n = |d|_F
//   if n > yield:  eps_p += (1 - exp(-creep dt)) (1 - yield / n) d
//   if |eps_p - b|_F > max:  eps_p = b + (eps_p - b) max / |eps_p - b|_F
// (b = 0, or eps_p right after the last reference update: see update()).
//
// Only the deviatoric excess over the yield surface flows, so (with the strain held fixed) n
// relaxes towards yield as exp(-creep t): the update is the exact solution of
// d eps_p / dt = creep (n - yield) d / n over the step, and the result converges as dt shrinks
// (O'Brien's eps_p += dt creep eps_e does not: it depends on the step). Deviatoric flow keeps
// the volume: plastic deformation is isochoric, as for clay, wax or metals.
//
// Limits are per phyxel so that another stage (temperature) can change them between steps:
// write limits().yield[i], .creep[i], .max[i] (initialised from each phyxel's material; 0 creep
// = elastic phyxel).
#pragma once

#include <vector>

#include "sim/phyxels.h"

namespace pba {

class Plasticity {
 public:
  struct Limits {
    std::vector<double> yield, creep, max;
  };

  // `materials` is indexed by Phyxels::body. Allocates p.plastic_strain (zeros).
  Plasticity(Phyxels& p, const MaterialTable& materials);

  // Advances eps_p over dt for the deformation gradients `f` (the F_i of the last force
  // evaluation). Pinned phyxels do not flow. `baseline` (empty = zero) is eps_p right after the
  // last reference update: max bounds |eps_p - baseline|, the flow since then, so the elastic
  // strain a rebase carries in eps_p is never clamped away.
  void update(Phyxels& p, const std::vector<Mat3>& f, double dt,
              const std::vector<Mat3>& baseline = {}) const;

  // Plastic limits follow the melting state: yield_i = (1 - phi_i) yield_solid,i (a liquid has no
  // yield stress: all its deviatoric strain flows at the creep rate). Reads p.liquid_fraction.
  void follow_melting(const Phyxels& p);

  Limits& limits() { return limits_; }
  const Limits& limits() const { return limits_; }

  // One phyxel's update, exposed for tests: returns the new eps_p.
  static Mat3 flow(const Mat3& strain, const Mat3& plastic, double yield, double creep, double max,
                   double dt, const Mat3& baseline = Mat3::Zero());

  // Its evolving state (sim/state_archive.h): melting lowers the yield.
  template <class A>
  void state(A& a) {
    a(limits_.yield, limits_.creep, limits_.max);
  }

 private:
  Limits limits_;
  std::vector<double> solid_yield_;  // the material's yield, before melting
};

}  // namespace pba
