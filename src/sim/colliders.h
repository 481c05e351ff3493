// Static colliders (plane, box, sphere) with Coulomb friction and restitution, resolved per
// phyxel after the position update: the phyxel is projected out of the solid, its normal
// velocity reflected by the restitution, and its tangential velocity reduced by friction.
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
};

// Resolves contacts of all phyxels, each a sphere of `radius` (about half its spacing, so the
// sampled surface rests on a collider instead of sinking into it); returns the number of
// phyxels in contact. Pinned phyxels are held where they are (a clamp inside a wall is not
// pushed out of it).
std::size_t resolve_collisions(const std::vector<Collider>& colliders,
                               std::span<const double> radius, std::span<const std::uint8_t> pinned,
                               std::span<Vec3> position, std::span<Vec3> velocity);

}  // namespace pba
