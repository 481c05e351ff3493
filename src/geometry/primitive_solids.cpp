// Analytic primitives: box, sphere, cylinder, torus, capsule (centred at the origin; axis y,
// torus in the xz plane). Surface candidates are drawn area-uniformly from the exact surface
// parametrisation, then thinned by Poisson-disk elimination (poisson_disk.h).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "geometry/poisson_disk.h"
#include "geometry/solid.h"
#include "util/error.h"

namespace pba {
namespace {

using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

void require_positive(double value, const char* what) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw InputError(std::string(what) + " must be positive and finite, got " +
                     std::to_string(value));
}

// Unit vector uniform on the sphere (Archimedes: z uniform in [-1, 1]).
Vector3d uniform_direction(Random& rng) {
  const double z = rng.uniform(-1.0, 1.0);
  const double phi = rng.uniform(0.0, 2.0 * kPi);
  const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {s * std::cos(phi), z, s * std::sin(phi)};
}

SurfacePoint point(const Vector3d& position, const Vector3d& normal) {
  SurfacePoint p;
  p.position = position;
  p.normal = normal;
  return p;
}

class Box final : public Solid {
 public:
  explicit Box(const Vector3d& extents) : half_(0.5 * extents) {
    for (int i = 0; i < 3; ++i) require_positive(extents[i], "box extent");
  }
  bool contains(const Vector3d& p) const override {
    return std::abs(p.x()) <= half_.x() && std::abs(p.y()) <= half_.y() &&
           std::abs(p.z()) <= half_.z();
  }
  Aabb bounds() const override { return {-half_, half_}; }
  double volume() const override { return 8.0 * half_.prod(); }
  std::vector<SurfacePoint> sample_surface(double spacing, std::uint64_t seed) const override {
    // Face pair k (normal ±e_k) has area 4 h_i h_j each.
    const Vector3d face_area(4.0 * half_.y() * half_.z(), 4.0 * half_.x() * half_.z(),
                             4.0 * half_.x() * half_.y());
    const double total = 2.0 * face_area.sum();
    return poisson_disk_sample(total, spacing, seed, [&](Random& rng) {
      double u = rng.uniform() * 0.5 * total;
      const double sign = rng.uniform() < 0.5 ? -1.0 : 1.0;
      int k = 0;
      while (k < 2 && u >= face_area[k]) u -= face_area[k++];
      Vector3d position, normal = Vector3d::Zero();
      for (int i = 0; i < 3; ++i) position[i] = rng.uniform(-half_[i], half_[i]);
      position[k] = sign * half_[k];
      normal[k] = sign;
      return point(position, normal);
    });
  }
  // The two other face pairs: the nearer face of each within reach.
  std::vector<ClipPlane> sharp_edges(const Vector3d& p, const Vector3d& n,
                                     double reach) const override {
    std::vector<ClipPlane> planes;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(n[k]) > 0.5 || half_[k] - std::abs(p[k]) >= reach) continue;
      Vector3d m = Vector3d::Zero();
      m[k] = p[k] < 0 ? -1.0 : 1.0;
      planes.push_back({m, half_[k]});
    }
    return planes;
  }

 private:
  Vector3d half_;
};

class Sphere final : public Solid {
 public:
  explicit Sphere(double radius) : radius_(radius) { require_positive(radius, "sphere radius"); }
  bool contains(const Vector3d& p) const override { return p.squaredNorm() <= radius_ * radius_; }
  Aabb bounds() const override {
    return {Vector3d::Constant(-radius_), Vector3d::Constant(radius_)};
  }
  double volume() const override { return 4.0 / 3.0 * kPi * radius_ * radius_ * radius_; }
  std::vector<SurfacePoint> sample_surface(double spacing, std::uint64_t seed) const override {
    return poisson_disk_sample(4.0 * kPi * radius_ * radius_, spacing, seed, [&](Random& rng) {
      const Vector3d n = uniform_direction(rng);
      return point(radius_ * n, n);
    });
  }

 private:
  double radius_;
};

class Cylinder final : public Solid {
 public:
  Cylinder(double radius, double height) : radius_(radius), half_height_(0.5 * height) {
    require_positive(radius, "cylinder radius");
    require_positive(height, "cylinder height");
  }
  bool contains(const Vector3d& p) const override {
    return std::abs(p.y()) <= half_height_ && p.x() * p.x() + p.z() * p.z() <= radius_ * radius_;
  }
  Aabb bounds() const override {
    const Vector3d h(radius_, half_height_, radius_);
    return {-h, h};
  }
  double volume() const override { return kPi * radius_ * radius_ * 2.0 * half_height_; }
  std::vector<SurfacePoint> sample_surface(double spacing, std::uint64_t seed) const override {
    const double side = 2.0 * kPi * radius_ * 2.0 * half_height_;
    const double cap = kPi * radius_ * radius_;
    const double total = side + 2.0 * cap;
    return poisson_disk_sample(total, spacing, seed, [&](Random& rng) {
      const double u = rng.uniform() * total;
      const double phi = rng.uniform(0.0, 2.0 * kPi);
      const double c = std::cos(phi), s = std::sin(phi);
      if (u < side) {
        const double y = rng.uniform(-half_height_, half_height_);
        return point({radius_ * c, y, radius_ * s}, {c, 0.0, s});
      }
      const double sign = u < side + cap ? 1.0 : -1.0;
      const double r = radius_ * std::sqrt(rng.uniform());  // area-uniform on the disc
      return point({r * c, sign * half_height_, r * s}, {0.0, sign, 0.0});
    });
  }
  // The rims: a side point near a cap meets the cap's plane; a cap point near the rim meets
  // the side's tangent plane where the radius through it crosses the rim.
  std::vector<ClipPlane> sharp_edges(const Vector3d& p, const Vector3d& n,
                                     double reach) const override {
    const double rho = std::hypot(p.x(), p.z());
    if (std::abs(n.y()) < 0.5) {
      if (half_height_ - std::abs(p.y()) >= reach) return {};
      return {{Vector3d(0.0, p.y() < 0 ? -1.0 : 1.0, 0.0), half_height_}};
    }
    if (radius_ - rho >= reach || rho <= 0.0) return {};
    return {{Vector3d(p.x() / rho, 0.0, p.z() / rho), radius_}};
  }

 private:
  double radius_, half_height_;
};

class Torus final : public Solid {
 public:
  Torus(double major, double minor) : major_(major), minor_(minor) {
    require_positive(major, "torus major radius");
    require_positive(minor, "torus minor radius");
    if (!(minor < major))
      throw InputError("torus minor radius (" + std::to_string(minor) +
                       ") must be smaller than its major radius (" + std::to_string(major) + ")");
  }
  bool contains(const Vector3d& p) const override {
    const double q = std::hypot(p.x(), p.z()) - major_;
    return q * q + p.y() * p.y() <= minor_ * minor_;
  }
  Aabb bounds() const override {
    const Vector3d h(major_ + minor_, minor_, major_ + minor_);
    return {-h, h};
  }
  double volume() const override { return 2.0 * kPi * kPi * major_ * minor_ * minor_; }
  std::vector<SurfacePoint> sample_surface(double spacing, std::uint64_t seed) const override {
    const double area = 4.0 * kPi * kPi * major_ * minor_;
    return poisson_disk_sample(area, spacing, seed, [&](Random& rng) {
      // Area element (R + r cos v) r du dv: draw v by rejection against R + r.
      double v = 0.0;
      do {
        v = rng.uniform(0.0, 2.0 * kPi);
      } while (rng.uniform() * (major_ + minor_) > major_ + minor_ * std::cos(v));
      const double u = rng.uniform(0.0, 2.0 * kPi);
      const Vector3d radial(std::cos(u), 0.0, std::sin(u));
      const Vector3d n = std::cos(v) * radial + Vector3d(0.0, std::sin(v), 0.0);
      return point(major_ * radial + minor_ * n, n);
    });
  }

 private:
  double major_, minor_;
};

class Capsule final : public Solid {
 public:
  Capsule(double radius, double height) : radius_(radius), half_height_(0.5 * height) {
    require_positive(radius, "capsule radius");
    require_positive(height, "capsule height");
  }
  bool contains(const Vector3d& p) const override {
    const double y = std::clamp(p.y(), -half_height_, half_height_);
    return (p - Vector3d(0.0, y, 0.0)).squaredNorm() <= radius_ * radius_;
  }
  Aabb bounds() const override {
    const Vector3d h(radius_, half_height_ + radius_, radius_);
    return {-h, h};
  }
  double volume() const override {
    return kPi * radius_ * radius_ * (2.0 * half_height_ + 4.0 / 3.0 * radius_);
  }
  std::vector<SurfacePoint> sample_surface(double spacing, std::uint64_t seed) const override {
    const double side = 2.0 * kPi * radius_ * 2.0 * half_height_;
    const double caps = 4.0 * kPi * radius_ * radius_;
    return poisson_disk_sample(side + caps, spacing, seed, [&](Random& rng) {
      if (rng.uniform() * (side + caps) < side) {
        const double phi = rng.uniform(0.0, 2.0 * kPi);
        const double y = rng.uniform(-half_height_, half_height_);
        const Vector3d n(std::cos(phi), 0.0, std::sin(phi));
        return point(radius_ * n + Vector3d(0.0, y, 0.0), n);
      }
      // A uniform sphere point, moved to the hemisphere on its side of the cylinder.
      const Vector3d n = uniform_direction(rng);
      const double shift = n.y() >= 0.0 ? half_height_ : -half_height_;
      return point(radius_ * n + Vector3d(0.0, shift, 0.0), n);
    });
  }

 private:
  double radius_, half_height_;
};

}  // namespace

std::unique_ptr<Solid> make_box(const Eigen::Vector3d& extents) {
  return std::make_unique<Box>(extents);
}
std::unique_ptr<Solid> make_sphere(double radius) {
  return std::make_unique<Sphere>(radius);
}
std::unique_ptr<Solid> make_cylinder(double radius, double height) {
  return std::make_unique<Cylinder>(radius, height);
}
std::unique_ptr<Solid> make_torus(double major, double minor) {
  return std::make_unique<Torus>(major, minor);
}
std::unique_ptr<Solid> make_capsule(double radius, double height) {
  return std::make_unique<Capsule>(radius, height);
}

}  // namespace pba
