// Static colliders (plane, box, sphere) with Coulomb friction and restitution. The response of
// a phyxel in contact: its normal velocity reflected by the restitution, its tangential velocity
// reduced by friction, and after the position update it is projected out of the solid.
//
// With implicit damping the velocity response must come before the damping solve, and the
// solve must keep it (constrain_contact_velocities): otherwise the elastic push of a compressed
// contact layer into the collider is spread through the body by the strongly coupling viscous
// solve before the collider cancels it, the collider's reaction is lost, and an impact gains
// energy (docs/physics.md "Contact with colliders").
#pragma once

#include <span>
#include <vector>

#include "sim/phyxels.h"

namespace pba {

struct Collider {
  enum class Shape { Plane, Box, Sphere };
  Shape shape = Shape::Plane;
  Vec3 point = Vec3::Zero();                    // plane
  Vec3 normal = Vec3::UnitY();                  // plane, unit
  Vec3 min = Vec3::Zero(), max = Vec3::Zero();  // box
  Vec3 center = Vec3::Zero();                   // sphere
  double radius = 0;                            // sphere
  double friction = 0.5;
  double restitution = 0.0;

  // Signed distance (negative inside) and outward normal at p.
  double distance(const Vec3& p, Vec3* outward) const;
  // Whether distance(p) - r >= 0 certainly holds without computing it: a box's largest outside
  // offset is at most its distance (sqrt(fl(m^2)) == m, and adding squares only grows the sum).
  // A cheap test for the many phyxels far from a box.
  bool clear_of(const Vec3& p, double r) const {
    if (shape != Shape::Box) return false;
    const Vec3 c = 0.5 * (min + max), half = 0.5 * (max - min);
    const double q = ((p - c).cwiseAbs() - half).maxCoeff();
    return q > 0 && q >= r;
  }
};

// Resolves contacts of all phyxels, each a sphere of `radius` (about half its spacing, so the
// sampled surface rests on a collider instead of sinking into it); returns the number of
// phyxels in contact. Pinned phyxels are held where they are (a clamp inside a wall is not
// pushed out of it).
std::size_t resolve_collisions(const std::vector<Collider>& colliders,
                               std::span<const double> radius, std::span<const std::uint8_t> pinned,
                               std::span<Vec3> position, std::span<Vec3> velocity);

// Before an implicit velocity solve: every phyxel that would be inside a collider after a step
// dt at its current velocity gets the velocity response now, and `normal[i]` the collider's
// outward normal there (zero where there is no contact), which the solve then holds fixed.
// Returns the number of phyxels in contact.
std::size_t constrain_contact_velocities(const std::vector<Collider>& colliders,
                                         std::span<const double> radius,
                                         std::span<const std::uint8_t> pinned,
                                         std::span<const Vec3> position, double dt,
                                         std::span<Vec3> velocity, std::span<Vec3> normal);

}  // namespace pba
