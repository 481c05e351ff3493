// The simulator: a list of stages built from the setup (docs/design.md, The stages), advanced with
// symplectic Euler (v += dt a; x += dt v) at a step no larger than the CFL limit.
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "sim/body_contact.h"
#include "sim/fluid_forces.h"
#include "sim/heat.h"
#include "sim/implicit_damping.h"
#include "sim/internal_forces.h"
#include "sim/plasticity.h"
#include "sim/reference_update.h"
#include "sim/simulation_setup.h"
#include "sim/sph_neighbors.h"

namespace pba {

struct EnergyReport {
  double kinetic = 0, gravity = 0;
  EnergyParts internal;
  double pressure = 0;  // compressed liquid (sim/fluid_forces.h); 0 without melting
  double total() const { return kinetic + gravity + internal.total() + pressure; }
};

class Simulator {
 public:
  explicit Simulator(SimulationSetup setup);
  // The stages hold references into the simulator (phyxels, material table, stage list).
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  // Advances to simulated time t in equal substeps no larger than time_step().
  void advance_to(double t);
  void step(double dt);

  double time() const { return time_; }
  double time_step() const { return dt_; }  // the step used (after CFL limiting)
  double cfl_time_step() const { return dt_cfl_; }
  // Highest angular frequency of the discrete operator at rest (rad/s).
  double omega_max() const { return omega_max_; }
  std::size_t substeps() const { return substeps_; }
  const Phyxels& phyxels() const { return p_; }
  Phyxels& mutable_phyxels() { return p_; }  // tests and test hooks (NaN injection)
  // Called between substeps of advance_to; may throw to abandon the run (SIGINT/SIGTERM).
  void set_abort_check(std::function<void()> check) { abort_check_ = std::move(check); }
  const Neighborhoods& neighborhoods() const { return nb_; }
  const RestStateReport& rest_report() const { return rest_report_; }
  const std::vector<std::size_t>& body_begin() const { return body_begin_; }
  // The setup, less the bodies' per-phyxel arrays (rest, velocity, volume, pinned, ghosts),
  // which are in phyxels().
  const SimulationSetup& setup() const { return setup_; }
  // Heat and liquid stages: null unless the job has them.
  const Heat* heat() const { return heat_ ? &*heat_ : nullptr; }
  Heat* mutable_heat() { return heat_ ? &*heat_ : nullptr; }  // tests: change a plate
  const FluidForces* fluid() const { return fluid_ ? &*fluid_ : nullptr; }
  const SphNeighbors* sph_neighbors() const { return sph_ ? &*sph_ : nullptr; }
  const BodyContact* contact() const { return contact_ ? &*contact_ : nullptr; }

  std::vector<Mat3> deformation_gradients() const { return forces_->deformation_gradients(p_); }
  std::vector<double> gradient_determinants() const { return forces_->gradient_determinants(p_); }

  // === Plasticity and flow (hooks for other stages, e.g. temperature)
  // The plasticity stage, null unless a body is plastic; its limits() are per phyxel.
  Plasticity* plasticity() { return plasticity_ ? &*plasticity_ : nullptr; }
  // The reference-update stage, null until a body has flowed or can flow.
  const ReferenceUpdate* reference_update() const { return reference_ ? &*reference_ : nullptr; }
  // Makes the current configuration of the flagged bodies (one flag per body) their rest state
  // now, then re-measures the stable step. rebase_phyxels rebases the bodies holding `ids`.
  void rebase_bodies(const std::vector<std::uint8_t>& bodies);
  void rebase_phyxels(const std::vector<std::uint32_t>& ids);
  EnergyReport energy() const;
  // Energy the stages add on purpose, which the watchdog must not take for an instability:
  // the change of elastic energy at every rebase so far (sim/reference_update.h), and the
  // stiffness a cooling phyxel regains, sum_i max(0, s_i - before_i) / s_i U_i, for the
  // stiffness scales `before` of an earlier time (empty: none).
  double rebase_energy() const { return rebase_energy_; }
  double stiffening_energy(const std::vector<double>& before) const;
  // Stage name -> seconds spent; only stages that exist appear.
  const std::map<std::string, double>& stage_seconds() const { return stage_seconds_; }
  std::vector<std::string> stage_names() const;
  // Damping solver statistics (iterations summed over substeps).
  std::size_t damping_iterations() const { return damping_iterations_; }
  // Bytes held by all per-phyxel and per-edge arrays (capacities), for the memory benchmark.
  std::size_t state_bytes() const;
  // The whole evolving state (sim/state_archive.h), for checkpoints: read into a simulator
  // built from the same setup, it continues bit-identically. Stage timings are not state.
  template <class A>
  void state(A& a) {
    bool has_reference = reference_.has_value();  // the only stage a run may add
    a(has_reference);
    if constexpr (A::reading)
      if (has_reference) add_reference_update();
    a(p_, nb_, contact_radius_, contact_normal_, rebased_, rebase_energy_, time_, dt_, dt_cfl_,
      omega_max_, dt_wave_, power_direction_, substeps_, damping_iterations_, heat_pending_);
    const auto stage = [&](auto& s) {
      if (s) a(*s);
    };
    stage(damping_), stage(contact_), stage(sph_), stage(heat_), stage(fluid_);
    stage(plasticity_), stage(reference_);
  }

 private:
  // One entry of a substep: its name (the key of stage_seconds) and what it does.
  struct Stage {
    const char* name;
    std::function<void(double dt)> run;
  };
  void reserve_phyxels();
  void add_body(std::size_t b);
  void add_ghosts(const BodySetup& body, std::uint32_t first);
  void build_stages();
  void set_contact_radii();
  void order_stages();          // fills stages_ from the stages that exist
  void add_reference_update();  // the one stage a run may add (a rebase, a checkpoint)
  void kick(double dt);
  void drift(double dt);
  void step_heat();  // advances the heat over heat_pending_
  void check_finite() const;
  void report_non_finite(std::ptrdiff_t first_bad) const;  // throws unless first_bad == size
  void update_time_step(int power_iterations);
  double wave_time_step() const;  // CFL from the wave speed and the current r_bar
  std::vector<std::uint8_t> melting_bodies() const;  // one flag per body
  template <typename F>
  void timed(const char* stage, F&& f);

  SimulationSetup setup_;
  const MaterialTable materials_;  // one per body, from setup_: what every stage reads
  Phyxels p_;
  Neighborhoods nb_;
  std::vector<std::size_t> body_begin_;
  RestStateReport rest_report_;
  std::unique_ptr<InternalForces> forces_;
  std::optional<ImplicitDamping> damping_;
  std::optional<BodyContact> contact_;  // two or more bodies, or a plastic one (self-contact)
  std::optional<SphNeighbors> sph_;     // heat and fluid: current-configuration neighbours
  std::optional<Heat> heat_;            // only when a body has thermal parameters
  std::optional<FluidForces> fluid_;    // only when a body melts
  double heat_pending_ = 0;             // s of substeps the heat has not been advanced over
  std::vector<double> contact_radius_;  // of each phyxel against colliders
  std::vector<Vec3> contact_normal_;    // colliders touched in this substep (damping solve)

  // Plasticity and flow: constructed only with a plastic body / a flow threshold (or a rebase).
  std::vector<int> body_k_;
  std::optional<Plasticity> plasticity_;
  std::optional<ReferenceUpdate> reference_;
  bool rebased_ = false;      // the rest state changed in this substep
  double rebase_energy_ = 0;  // J, summed change of the internal energy at rebases

  double time_ = 0, dt_ = 0, dt_cfl_ = 0;
  double omega_max_ = 0, dt_wave_ = 0;
  std::vector<Vec3> power_direction_;  // warm start of the stiffness power iteration
  std::size_t substeps_ = 0, damping_iterations_ = 0;
  std::vector<Stage> stages_;     // a substep, in order (order_stages)
  std::ptrdiff_t first_bad_ = 0;  // first non-finite phyxel of the last drift (size = none)
  std::function<void()> abort_check_;
  std::map<std::string, double> stage_seconds_;
};

}  // namespace pba
