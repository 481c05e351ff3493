// Solids centred at the origin: inside test, bounds, exact volume and blue-noise surface
// samples. Primitives are analytic; a mesh solid uses the generalized winding number
// (Jacobson et al. 2013) for its inside test.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "geometry/triangle_mesh.h"

namespace pba {

struct Aabb {
  Eigen::Vector3d min, max;
};

// A half-space m·x <= h of a solid's own frame (m unit): a sharp edge's other face.
struct ClipPlane {
  Eigen::Vector3d m;
  double h = 0;
};

struct SurfacePoint {
  Eigen::Vector3d position;
  Eigen::Vector3d normal;  // unit, outward
  Eigen::Vector3f color = Eigen::Vector3f::Ones();
  bool has_color = false;
};

class Solid {
 public:
  virtual ~Solid() = default;
  // Whether p lies inside (points on the surface may go either way). Thread-safe.
  virtual bool contains(const Eigen::Vector3d& p) const = 0;
  virtual Aabb bounds() const = 0;
  // Exact volume (analytic, or the mesh's signed volume).
  virtual double volume() const = 0;
  // Blue-noise (Poisson-disk) samples on the surface, no two closer than `spacing`, every
  // surface point within about `spacing` of a sample (density about 0.7 / spacing^2),
  // area-uniform; deterministic for a seed.
  virtual std::vector<SurfacePoint> sample_surface(double spacing, std::uint64_t seed) const = 0;
  // The faces that meet the face of surface point (p, n) at a sharp edge within `reach` of p,
  // as planes the surface lies behind (at most two: a box corner): the clip planes of a splat
  // there (render/splat_frame.h). None on smooth solids.
  virtual std::vector<ClipPlane> sharp_edges(const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                                             double reach) const {
    (void)p, (void)n, (void)reach;
    return {};
  }
  // The planes of the surface's own faces within `reach` of p that the surface within
  // `reach` lies behind (a convex patch's facets, as at a mesh's thin tip): bounds on where a
  // splat there may reach. None on solids without faces.
  virtual std::vector<ClipPlane> supporting_faces(const Eigen::Vector3d& p, double reach) const {
    (void)p, (void)reach;
    return {};
  }
};

// === Primitives (all dimensions in metres, centred at the origin)
std::unique_ptr<Solid> make_box(const Eigen::Vector3d& extents);  // full extents
std::unique_ptr<Solid> make_sphere(double radius);
std::unique_ptr<Solid> make_cylinder(double radius, double height);  // axis y
std::unique_ptr<Solid> make_torus(double major, double minor);       // in the xz plane
std::unique_ptr<Solid> make_capsule(double radius, double height);   // cylinder part height, axis y

// === Mesh
// Validates the mesh (closed, consistently oriented; an inverted mesh is flipped), recentres
// it so its bounding-box centre is the origin, then scales it by `scale`. `name` only
// appears in error messages. Throws InputError.
std::unique_ptr<Solid> make_mesh_solid(TriangleMesh mesh, double scale,
                                       const std::string& name = "mesh");

}  // namespace pba
