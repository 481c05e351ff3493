#include "sim/colliders.h"

#include <algorithm>
#include <cmath>

namespace pba {

double Collider::distance(const Vec3& p, Vec3* outward) const {
  switch (shape) {
    case Shape::Plane:
      *outward = normal;
      return (p - point).dot(normal);
    case Shape::Sphere: {
      const Vec3 r = p - center;
      const double len = r.norm();
      *outward = len > 0 ? Vec3(r / len) : Vec3::UnitY();
      return len - radius;
    }
    case Shape::Box: {
      const Vec3 c = 0.5 * (min + max), half = 0.5 * (max - min);
      const Vec3 q = (p - c).cwiseAbs() - half;
      if (q.maxCoeff() > 0) {  // outside: distance to the box
        const Vec3 outside = q.cwiseMax(0.0);
        const double len = outside.norm();
        Vec3 dir = outside.cwiseProduct((p - c).cwiseSign());
        *outward = len > 0 ? Vec3(dir / len) : Vec3::UnitY();
        return len;
      }
      int axis;  // inside: leave through the nearest face
      q.maxCoeff(&axis);
      *outward = Vec3::Zero();
      (*outward)[axis] = p[axis] >= c[axis] ? 1.0 : -1.0;
      return q[axis];
    }
  }
  return 1.0;
}

namespace {
// Restitution of the normal velocity and Coulomb friction on the tangential one: the normal
// impulse (1 + e)|vn| bounds the tangential one. Nothing for a phyxel already separating.
void respond(const Collider& c, const Vec3& nrm, Vec3& v) {
  const double vn = v.dot(nrm);
  if (vn >= 0) return;
  const Vec3 vt = v - vn * nrm;
  const double vt_len = vt.norm();
  const double dvn = (1.0 + c.restitution) * -vn;
  const double scale = vt_len > 0 ? std::max(0.0, 1.0 - c.friction * dvn / vt_len) : 0.0;
  v = vt * scale - c.restitution * vn * nrm;
}
}  // namespace

std::size_t resolve_collisions(const std::vector<Collider>& colliders,
                               std::span<const double> radius, std::span<const std::uint8_t> pinned,
                               std::span<Vec3> position, std::span<Vec3> velocity) {
  std::size_t contacts = 0;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(position.size());
#pragma omp parallel for schedule(static) reduction(+ : contacts)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    if (pinned[i]) continue;
    for (const Collider& c : colliders) {
      if (c.clear_of(position[i], radius[i])) continue;
      Vec3 nrm;
      const double d = c.distance(position[i], &nrm) - radius[i];
      if (d >= 0) continue;
      ++contacts;
      position[i] -= d * nrm;
      respond(c, nrm, velocity[i]);
    }
  }
  return contacts;
}

std::size_t constrain_contact_velocities(const std::vector<Collider>& colliders,
                                         std::span<const double> radius,
                                         std::span<const std::uint8_t> pinned,
                                         std::span<const Vec3> position, double dt,
                                         std::span<Vec3> velocity, std::span<Vec3> normal) {
  std::size_t contacts = 0;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(position.size());
#pragma omp parallel for schedule(static) reduction(+ : contacts)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    normal[i].setZero();
    if (pinned[i]) continue;
    for (const Collider& c : colliders) {
      const Vec3 next = position[i] + dt * velocity[i];
      if (c.clear_of(next, radius[i])) continue;
      Vec3 nrm;
      if (c.distance(next, &nrm) - radius[i] >= 0) continue;
      ++contacts;
      respond(c, nrm, velocity[i]);
      normal[i] = nrm;  // the last collider's, where a phyxel touches two
    }
  }
  return contacts;
}

}  // namespace pba
