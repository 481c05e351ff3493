#include "sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "sim/capacity.h"
#include "sim/deterministic_sum.h"
#include "sim/stable_step.h"
#include "util/error.h"

namespace pba {

namespace {

using Index = std::ptrdiff_t;
using Clock = std::chrono::steady_clock;

MaterialTable material_table(const SimulationSetup& setup) {
  MaterialTable t;
  for (const BodySetup& b : setup.bodies) t.push_back(b.material);
  return t;
}

}  // namespace

Simulator::Simulator(SimulationSetup setup)
    : setup_(std::move(setup)), materials_(material_table(setup_)) {
  body_begin_.push_back(0);
  reserve_phyxels();
  for (std::size_t b = 0; b < setup_.bodies.size(); ++b) add_body(b);
  p_.force.assign(p_.size(), Vec3::Zero());
  for (const MaterialParams& m : materials_) setup_.rest.hourglass_sums |= m.hourglass > 0;
  rest_report_ = build_rest_state(p_, nb_, body_begin_, body_k_, setup_.rest);
  build_stages();
  dt_cfl_ = wave_time_step();
  if (!std::isfinite(dt_cfl_) || dt_cfl_ <= 0)
    throw InputError("cannot choose a time step: phyxels have no neighbours");
  if (fluid_) dt_cfl_ = std::min(dt_cfl_, setup_.cfl * fluid_->stable_step());
  dt_wave_ = dt_cfl_;
  update_time_step(24);  // shifted at rest (sim/stable_step.h)
  for (const std::string& s : stage_names()) stage_seconds_[s] = 0.0;
}

// The phyxels of body b, appended to p_ (the phyxels' global index order is body order).
void Simulator::add_body(std::size_t b) {
  const BodySetup& body = setup_.bodies[b];
  const std::size_t n = body.rest.size();
  if (n == 0) throw InputError("object '" + body.name + "' has no phyxels");
  // Each phyxel stands for its part of the solid (the scene builder's cells), or without
  // volumes for an equal share: masses sum to density * solid volume.
  if (!body.volume.empty() && body.volume.size() != n)
    throw InputError("object '" + body.name + "': " + std::to_string(body.volume.size()) +
                     " phyxel volumes for " + std::to_string(n) + " phyxels");
  for (double v : body.volume)
    if (!(v > 0) || !std::isfinite(v))
      throw InputError("object '" + body.name + "': phyxel volumes must be positive");
  const double share = body.solid_volume / static_cast<double>(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double vol = body.volume.empty() ? share : body.volume[k];
    p_.rest.push_back(body.rest[k]);
    p_.position.push_back(body.rest[k]);
    p_.velocity.push_back(body.velocity.empty() ? Vec3::Zero() : body.velocity[k]);
    p_.mass.push_back(materials_[b].density * vol);
    p_.volume.push_back(vol);
    p_.body.push_back(static_cast<std::uint16_t>(b));
    const bool pin = !body.pinned.empty() && body.pinned[k];
    p_.pinned.push_back(pin);
  }
  if (!body.ghosts.empty()) add_ghosts(body, static_cast<std::uint32_t>(p_.rest.size() - n));
  body_begin_.push_back(p_.rest.size());
  body_k_.push_back(body.neighbors);
  // The phyxels hold them now: setup() keeps the body's parameters, not a second copy of its
  // per-phyxel arrays (57 B per phyxel at the set-up's peak).
  BodySetup& done = setup_.bodies[b];
  std::vector<Vec3>().swap(done.rest);
  std::vector<Vec3>().swap(done.velocity);
  std::vector<double>().swap(done.volume);
  std::vector<std::uint8_t>().swap(done.pinned);
  done.ghosts = ClampGhosts();
}

// Exact capacities: no slack, and no copy of a half-grown array at the set-up's peak.
void Simulator::reserve_phyxels() {
  std::size_t n = 0;
  for (const BodySetup& b : setup_.bodies) n += b.rest.size();
  p_.rest.reserve(n), p_.position.reserve(n), p_.velocity.reserve(n), p_.mass.reserve(n);
  p_.volume.reserve(n), p_.body.reserve(n), p_.pinned.reserve(n);
}

// The body's clamp ghosts (body-local indices), checked and appended as global indices.
void Simulator::add_ghosts(const BodySetup& body, std::uint32_t first) {
  const ClampGhosts& c = body.ghosts;
  const std::size_t n = body.rest.size();
  const bool sizes = c.offset.size() == c.ghost.size() + 1 && c.offset.front() == 0 &&
                     c.offset.back() == c.source.size() && c.weight.size() == c.source.size();
  bool valid = sizes;
  for (std::size_t k = 0; valid && k < c.ghost.size(); ++k)
    valid = c.ghost[k] < n && !body.pinned.empty() && body.pinned[c.ghost[k]];
  for (std::size_t e = 0; valid && e < c.source.size(); ++e)
    valid = c.source[e] < n && !body.pinned[c.source[e]];
  if (!valid)
    throw InputError("object '" + body.name +
                     "': clamp ghosts must be pinned phyxels interpolating free ones");
  ClampGhosts& g = p_.ghosts;
  for (std::size_t k = 0; k < c.ghost.size(); ++k) {
    g.ghost.push_back(first + c.ghost[k]);
    for (std::uint32_t e = c.offset[k]; e < c.offset[k + 1]; ++e)
      g.source.push_back(first + c.source[e]), g.weight.push_back(c.weight[e]);
    g.offset.push_back(static_cast<std::uint32_t>(g.source.size()));
  }
}

// The stages the bodies ask for (docs/design.md, The stages), then their order in a substep.
void Simulator::build_stages() {
  forces_ = std::make_unique<InternalForces>(p_, nb_, materials_);
  if (forces_->has_damping()) damping_.emplace(p_);
  std::vector<std::uint8_t> self_contact;
  bool plastic = false, flow = false;
  for (const MaterialParams& m : materials_) {
    plastic |= m.plasticity.has_value();
    flow |= m.plasticity && m.plasticity->flow > 0;
    self_contact.push_back(m.plasticity.has_value());
  }
  if (plastic) plasticity_.emplace(p_, materials_);
  // Melting bodies are rebased as their liquid flows (sim/reference_update.h).
  bool melting = false;
  for (const BodySetup& b : setup_.bodies) melting |= b.melting.has_value();
  if (flow || melting) reference_.emplace(p_, materials_, body_begin_, melting_bodies());
  if (setup_.bodies.size() > 1 || plastic)
    contact_.emplace(p_, nb_, setup_.contact_friction,
                     plastic ? std::move(self_contact) : std::vector<std::uint8_t>{});
  set_contact_radii();
  bool thermal = false;
  for (const BodySetup& b : setup_.bodies) thermal |= b.thermal.has_value();
  if (thermal) {
    sph_.emplace(p_);
    heat_.emplace(p_, nb_, setup_, contact_radius_);
    if (heat_->melts()) fluid_.emplace(p_, *sph_, setup_);
  }
  order_stages();
}

// Each phyxel's radius against the colliders: contact_radius() (0.4 r_bar, about 0.7 of the
// spacing), or, for a phyxel that starts closer to a collider than that but no closer than half
// of it, the clearance it starts with. A body placed on the ground as a job writes it (position
// = half its height) has its outer layer half a spacing from the ground: projecting that layer
// out at the first substep would compress it by a third of the spacing at once, which gave an
// undamped 8 cm box of the default material 100 times the scene's energy. So the body rests where
// it was placed. A phyxel deeper inside is pushed out as before (the watchdog sees the energy).
void Simulator::set_contact_radii() {
  contact_radius_.resize(p_.size());
  for (std::size_t i = 0; i < p_.size(); ++i) {
    double r = contact_radius(p_, i);
    Vec3 normal;
    for (const Collider& c : setup_.colliders)
      if (const double d = c.distance(p_.position[i], &normal); d < r && d >= 0.5 * r) r = d;
    contact_radius_[i] = r;
  }
}

// CFL: dt <= C * r_bar / c with the dilatational wave speed of each phyxel's material.
double Simulator::wave_time_step() const {
  double dt = INFINITY;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const double c = materials_[p_.body[i]].wave_speed();
    dt = std::min(dt, setup_.cfl * p_.mean_spacing[i] / c);
  }
  return dt;
}

// The one list of what a substep does, in order; the time-step measure runs per frame
// (advance_to) and is listed first. A name may appear twice: its times add up.
std::vector<std::string> Simulator::stage_names() const {
  std::vector<std::string> s = {"time_step"};
  for (const Stage& st : stages_)
    if (std::find(s.begin(), s.end(), st.name) == s.end()) s.push_back(st.name);
  return s;
}

// Without damping the velocity and position updates are one loop, and without colliders the
// watchdog's scan is part of it: fewer parallel regions (and barriers) per substep.
void Simulator::order_stages() {
  stages_.clear();
  // Plasticity and the reference update read the force pass's F_i; an elastic job keeps none.
  if (plasticity_ || reference_) forces_->keep_gradients();
  const auto add = [&](const char* name, std::function<void(double)> run) {
    stages_.push_back({name, std::move(run)});
  };
  const bool colliders = !setup_.colliders.empty();
  if (sph_) add("sph_neighbors", [this](double) { sph_->update(p_); });
  // Heat is lumped over substeps (sim/heat.h): it steps once the next substep would carry it
  // past max_interval or a collider has moved a phyxel's liquid fraction too far, over the
  // substeps since its last step and this one; advance_to ends with it up to date. The
  // colliders' exchange runs every substep.
  if (heat_)
    add("heat", [this](double dt) {
      heat_->touch_colliders(p_, dt);
      heat_pending_ += dt;
      if (!setup_.lump_heat || heat_pending_ + dt > heat_->max_interval() || heat_->phase_due())
        step_heat();
    });
  if (plasticity_ && heat_ && heat_->melts())
    add("plasticity", [this](double) { plasticity_->follow_melting(p_); });
  add("elastic", [this](double) { forces_->compute(p_, p_.force); });
  if (fluid_) add("fluid", [this](double) { fluid_->add_forces(p_, *sph_, p_.force); });
  if (plasticity_)
    add("plasticity", [this](double dt) {
      static const std::vector<Mat3> none;
      plasticity_->update(p_, forces_->last_gradients(), dt,
                          reference_ ? reference_->baseline() : none);
    });
  if (contact_) add("contact", [this](double dt) { contact_->add_forces(p_, dt, p_.force); });
  if (damping_) {
    add("integrate", [this](double dt) { kick(dt); });
    // The colliders' velocity response first, held by the solve (sim/colliders.h).
    if (colliders)
      add("colliders", [this](double dt) {
        contact_normal_.resize(p_.size());
        constrain_contact_velocities(setup_.colliders, contact_radius_, p_.pinned, p_.position, dt,
                                     p_.velocity, contact_normal_);
      });
    add("damping", [this](double dt) {
      damping_iterations_ +=
          damping_->apply(*forces_, p_, dt, p_.velocity, contact_normal_).iterations;
    });
  }
  add("integrate", [this](double dt) { drift(dt); });
  if (colliders)
    add("colliders", [this](double) {
      resolve_collisions(setup_.colliders, contact_radius_, p_.pinned, p_.position, p_.velocity);
    });
  add("watchdog", [this](double) {
    if (setup_.colliders.empty())
      report_non_finite(first_bad_);
    else
      check_finite();
  });
  if (reference_)
    add("reference_update", [this](double) {
      const std::vector<std::uint8_t> due = reference_->due(p_, forces_->last_gradients(), time_);
      if (!due.empty()) rebase_bodies(due);
    });
}

void Simulator::step_heat() {
  if (heat_pending_ > 0) heat_->step(p_, *sph_, heat_pending_);
  heat_pending_ = 0;
}

void Simulator::add_reference_update() {
  if (reference_) return;
  reference_.emplace(p_, materials_, body_begin_, melting_bodies());
  order_stages();
}

std::vector<std::uint8_t> Simulator::melting_bodies() const {
  std::vector<std::uint8_t> melts;
  for (const BodySetup& b : setup_.bodies) melts.push_back(b.melting.has_value());
  return melts;
}

void Simulator::rebase_bodies(const std::vector<std::uint8_t>& bodies) {
  add_reference_update();
  const std::vector<Mat3> f = forces_->deformation_gradients(p_);
  const std::size_t first_record = reference_->records().size();
  const std::vector<double> volume = p_.volume;
  const double energy_before = forces_->energy(p_).total();  // as energy() counts it
  reference_->rebase(p_, nb_, bodies, f, body_k_, setup_.rest, time_);
  // Contact radii follow the phyxel's volume (not the new r_bar: the 16 nearest of a phyxel in
  // a flattened sheet or puddle lie farther away, and the puddle would float on the plate);
  // then the wave-speed limit and the measured stable step (the new rest state may be stiffer).
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (p_.volume[i] != volume[i]) contact_radius_[i] *= std::cbrt(p_.volume[i] / volume[i]);
  if (contact_) contact_->update_radii(contact_radius_);
  rebase_energy_ += forces_->energy(p_).total() - energy_before;
  dt_wave_ = wave_time_step();
  // The old iterate is a poor start for the new operator, and power iteration converges from
  // below: measure longer than at a frame.
  update_time_step(20);
  for (std::size_t k = first_record; k < reference_->records().size(); ++k)
    reference_->mutable_records()[k].omega_max = omega_max_;
  rebased_ = true;
}

void Simulator::rebase_phyxels(const std::vector<std::uint32_t>& ids) {
  std::vector<std::uint8_t> bodies(setup_.bodies.size(), 0);
  for (std::uint32_t i : ids) bodies.at(p_.body.at(i)) = 1;
  rebase_bodies(bodies);
}

template <typename F>
void Simulator::timed(const char* stage, F&& f) {
  const auto t0 = Clock::now();
  f();
  stage_seconds_[stage] += std::chrono::duration<double>(Clock::now() - t0).count();
}

// The discrete operator's own limit, 2 / omega_max, scaled by the CFL factor, re-measured at
// the current deformation: large stretch or compression stiffens the material, and a step that
// was stable at rest is not stable there.
void Simulator::update_time_step(int iterations) {
  // Melting is reversible (sim/heat.h): a liquid that cools regains its stiffness within a
  // frame, so the step is measured on the solid operator (stiffness scale 1).
  std::vector<double> scale;
  if (!p_.stiffness_scale.empty()) {
    scale.assign(p_.size(), 1.0);
    std::swap(scale, p_.stiffness_scale);
  }
  const double lambda = max_stiffness_eigenvalue(*forces_, p_, power_direction_, iterations);
  if (!scale.empty()) std::swap(scale, p_.stiffness_scale);
  omega_max_ = std::sqrt(std::max(0.0, lambda));
  dt_cfl_ = dt_wave_;
  if (omega_max_ > 0) dt_cfl_ = std::min(dt_cfl_, setup_.cfl * 2.0 / omega_max_);
  dt_ = setup_.time_step > 0 ? std::min(setup_.time_step, dt_cfl_) : dt_cfl_;
}

void Simulator::advance_to(double t) {
  const double span = t - time_;
  if (span <= 0) return;
  timed("time_step", [&] { update_time_step(4); });
  // A count beyond a long (a subnormal step) would be undefined behaviour when converted.
  const double count = std::ceil(span / dt_ - 1e-9);
  if (!(count <= 1e9)) {  // 1e9 substeps would never finish anyway
    std::ostringstream o;
    o << "time step " << dt_ << " s would need " << count << " substeps to advance " << span
      << " s (more than 1e9): the time step is too small for this job (stiffness, phyxel spacing "
         "or time_step)";
    throw SimulationError(o.str());
  }
  long steps = std::max(1L, static_cast<long>(count));
  double h = span / steps;
  for (long k = 0; k < steps; ++k) {
    if (abort_check_) abort_check_();
    step(h);
    if (rebased_) {
      rebased_ = false;
      // A rebase re-measured the stable step: split what is left of the span anew if needed.
      const double rest_span = t - time_;
      const long left = steps - k - 1;
      if (left > 0 && h > dt_) {
        const long more = std::max(1L, static_cast<long>(std::ceil(rest_span / dt_ - 1e-9)));
        h = rest_span / more;
        steps = k + 1 + more;
      }
    }
  }
  if (heat_pending_ > 0)
    timed("heat", [&] {
      sph_->update(p_);  // the lists of the positions the last substep left
      step_heat();
    });
  time_ = t;  // no drift from summing steps
}

void Simulator::step(double dt) {
  for (const Stage& s : stages_) timed(s.name, [&] { s.run(dt); });
}

// The velocity update of the damped step (the damping solve then corrects it).
void Simulator::kick(double dt) {
  const Index n = static_cast<Index>(p_.size());
  const Vec3 g = setup_.gravity;
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    if (p_.pinned[i]) continue;
    p_.velocity[i] += dt * (p_.force[i] / p_.mass[i] + g);
  }
}

// The position update (with the velocity update when there is no damping stage); the state is
// then at time_ + dt. Without colliders the watchdog's finite scan is fused into it.
void Simulator::drift(double dt) {
  const Index n = static_cast<Index>(p_.size());
  const Vec3 g = setup_.gravity;
  const bool kick = !damping_, fused_check = setup_.colliders.empty();
  Index first_bad = n;
#pragma omp parallel for schedule(static) reduction(min : first_bad)
  for (Index i = 0; i < n; ++i) {
    if (p_.pinned[i]) {
      p_.velocity[i].setZero();
      p_.position[i] = p_.rest[i];
      continue;
    }
    if (kick) p_.velocity[i] += dt * (p_.force[i] / p_.mass[i] + g);
    p_.position[i] += dt * p_.velocity[i];
    if (fused_check && !(p_.position[i].allFinite() && p_.velocity[i].allFinite()))
      first_bad = std::min(first_bad, i);
  }
  first_bad_ = first_bad;
  time_ += dt;
  ++substeps_;
}

// Watchdog, per substep: a NaN or inf stops the run naming the phyxel and the quantity.
void Simulator::check_finite() const {
  const Index n = static_cast<Index>(p_.size());
  Index first_bad = n;
#pragma omp parallel for schedule(static) reduction(min : first_bad)
  for (Index i = 0; i < n; ++i)
    if (!p_.position[i].allFinite() || !p_.velocity[i].allFinite())
      first_bad = std::min(first_bad, i);
  report_non_finite(first_bad);
}

void Simulator::report_non_finite(std::ptrdiff_t first_bad) const {
  if (first_bad == static_cast<Index>(p_.size())) return;
  const bool pos = !p_.position[first_bad].allFinite(), vel = !p_.velocity[first_bad].allFinite();
  std::ostringstream s;
  s << "simulation became unstable at t = " << time_ << " s (substep " << substeps_ << "): phyxel "
    << first_bad << " of object '" << setup_.bodies[p_.body[first_bad]].name
    << "' has a non-finite "
    << (pos && vel ? "position and velocity"
        : pos      ? "position"
                   : "velocity");
  throw SimulationError(s.str());
}

EnergyReport Simulator::energy() const {
  EnergyReport e;
  e.kinetic = deterministic_sum<double>(
      p_.size(), [&](std::size_t i) { return 0.5 * p_.mass[i] * p_.velocity[i].squaredNorm(); });
  e.gravity = deterministic_sum<double>(
      p_.size(), [&](std::size_t i) { return -p_.mass[i] * setup_.gravity.dot(p_.position[i]); });
  e.internal = forces_->energy(p_);
  if (fluid_) e.pressure = fluid_->pressure_energy(p_);
  return e;
}

double Simulator::stiffening_energy(const std::vector<double>& before) const {
  const std::vector<double>& now = p_.stiffness_scale;
  if (before.size() != now.size() || now.empty()) return 0.0;
  std::vector<double> weight(now.size(), 0.0);
  for (std::size_t i = 0; i < now.size(); ++i)
    if (now[i] > before[i]) weight[i] = (now[i] - before[i]) / now[i];
  return forces_->energy(p_, weight).total();
}

std::size_t Simulator::state_bytes() const {
  std::size_t b = capacity_bytes(p_.rest, p_.mass, p_.volume, p_.support, p_.mean_spacing, p_.body,
                                 p_.pinned, p_.position, p_.velocity, p_.force);
  b += capacity_bytes(nb_.offset, nb_.index, nb_.weight, nb_.moment_inverse, nb_.hourglass_scale,
                      nb_.reverse_offset, nb_.reverse_source, nb_.reverse_edge, nb_.mls_sum,
                      nb_.quadratic_row, nb_.quadratic, nb_.rest_sum, nb_.rest_moment);
  b += capacity_bytes(nb_.quadratic_mls, nb_.quadratic_mls_offset);
  b += forces_->state_bytes();
  b += capacity_bytes(p_.plastic_strain, p_.rest_jacobian);
  if (damping_) b += damping_->state_bytes();
  return b;
}

}  // namespace pba
