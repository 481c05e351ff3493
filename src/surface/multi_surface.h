// Multi-representation surface (docs/method.md "Surfaces"): for objects that split, merge or melt.
// Once per output frame, update() runs these phases:
//   displace:  every surfel follows the first-order MLS field of its phyxels from a rest anchor
//              with fixed weights (surfel_binding.h, as SurfelDeformer);
//   measure:   the implicit surface of the current phyxels (ImplicitSurface) and the local
//              topological change at each of them (topology_measure.h);
//   classify:  per surfel, from those cues: back to the rest surface after a contact, kept as
//              displaced, blended towards its projection onto the implicit surface, or marked
//              for removal (left inside merged material, torn off the surface);
//   drop hidden: displaced surfels just behind implicit ones are marked too; all marked go;
//   resample:  crowded surfels are removed, gaps filled, moved surfels relaxed and their normals
//              and radii re-estimated (surfel_resampler.h);
//   re-anchor: surfels the implicit surface moved, and new ones, get a new anchor (the inverse
//              of the displacement map) and new weights.
// Reads the simulator's phyxels; never changes them.
#pragma once

#include <vector>

#include "surface/implicit_surface.h"
#include "surface/surfel_binding.h"
#include "surface/surfel_resampler.h"
#include "surface/surfels.h"
#include "surface/topology_measure.h"

namespace pba {

struct MultiSurfaceSettings {
  double kernel_factor = 2.0;  // implicit-surface kernel radius h_j = factor * mean spacing
  // The spacing in h_j is capped at this times the median mean spacing of the body's phyxels.
  // A sparse phyxel (a thin ear's tip, whose neighbours are far) would otherwise get a kernel
  // of many spacings (0.21 m against a median of 0.05 m on the wax bunny) that pulls x-bar
  // sideways across a thin sheet wherever it reaches: phi rises above 0 between the two
  // layers of the puddle and a slot opens through it (the dark crease at the foot of the last
  // bump, `SurfaceKernel`).
  double max_kernel_spacing = 1.5;
  double measure_factor = 3.0;  // neighbourhood radius of the topology measure, likewise
  // Isotropy (lambda_min / lambda_max) at or above which a phyxel counts as inside, and at or
  // below which it counts as boundary (docs/physics.md, "Surfaces through topology change").
  double interior_isotropy = 0.80;
  double boundary_isotropy = 0.50;
  // Change of neighbourhood shape (shape_change, weighted over a surfel's phyxels) where the
  // blend weight starts to rise from 0 and where it reaches 1 (implicit surface only). Smooth
  // deformation changes it too (a compressed phyxel lies closer to the surface), by up to
  // about 0.15 at 1.8 times stretch: the weight starts above that.
  double change_low = 0.18, change_high = 0.35;
  // A displaced surfel farther than these (times the kernel radius) from the implicit surface
  // has left it (a tear the phyxel measure misses): the blend weight rises to 1 between them.
  // The distance is measured from where the surfel lay at binding (its phi then): the rest
  // surface of thin or detailed parts (ears, a neck) is not phi = 0 of a coarse phyxel cloud.
  double distance_low = 0.25, distance_high = 0.5;
  // Liquid fraction (weighted over a surfel's phyxels) where the blend weight starts to rise
  // and reaches 1: molten material has no memory of its rest shape, so its surface is the
  // implicit one.
  double liquid_low = 0.2, liquid_high = 0.6;
  // A displaced surfel whose normal makes less than this cosine with the outward direction of
  // the implicit surface (x - xbar) takes the implicit surface.
  double facing_low = 0.0;
  // Output frames a surfel stays on the implicit surface (projected, relaxed, re-estimated)
  // after the last frame that blended it: lets a torn or parted region settle into a clean
  // surface before the displacement field takes over again.
  int implicit_frames = 10;
  // A re-anchored surfel whose region is back at rest (its phyxels' neighbourhoods within
  // change_low of their rest shape, nothing molten) has its anchor moved back onto the rest
  // surface: the implicit surface only stood in while the topology differed, and its offset
  // from the elastic body's surface (millimetres) would otherwise stay frozen into the anchors
  // as a step (a shadow band under grazing light, blobs_merge.toml). Anchors farther than
  // `rest_reach` (times the body's surfel spacing) from the rest surface are left (a tear or
  // a lasting merge has no rest counterpart); each frame moves `rest_rate` of the way.
  double rest_reach = 3.0;
  double rest_rate = 0.5;
  // A point whose kernel sum and relative kernel sum (FieldSample::fill) both exceed
  // surface + fraction * (interior - surface) (values at the rest surfels and deep rest
  // phyxels) lies inside material: a displaced surfel there is removed (a merge carried it
  // inside), a projection that ends there is rejected.
  double inside_fraction = 0.8;
  // A surfel of one body at a point where the field of the other bodies' phyxels has
  // |x - xbar| / rbar below this lies inside one of them (FieldSample::depth; 1 on the surface):
  // removed. (The kernel sums alone miss such points between the phyxels of a single body.)
  double other_depth = 0.5;
  ResampleSettings resample;
};

struct SurfaceUpdateStats {
  double displacement_s = 0, projection_s = 0, resampling_s = 0;
  std::size_t blended = 0, removed_inside = 0;
  std::size_t removed_hidden = 0;  // displaced surfels just behind the implicit surface
  ResampleStats resample;
};

class MultiSurface {
 public:
  // Takes the surfels of the bodies with `selected[body] != 0`; the phyxels of those bodies
  // make the implicit surface.
  MultiSurface(const Phyxels& p, const std::vector<std::size_t>& body_begin, const Surfels& rest,
               const std::vector<std::uint8_t>& selected, MultiSurfaceSettings settings = {});

  // `gradients` are the deformation gradients F_j of all phyxels for the current positions,
  // relative to `rest` (the rest positions the surfels were bound to: p.rest, or the origin of
  // a reference update with its origin gradients).
  void update(const Phyxels& p, std::span<const Vec3> rest, const std::vector<Mat3>& gradients);
  void update(const Phyxels& p, const std::vector<Mat3>& gradients) {
    update(p, p.rest, gradients);
  }

  const Surfels& surfels() const { return track_.surfels; }
  const ImplicitSurface& field() const { return field_; }
  const SurfaceUpdateStats& last_stats() const { return stats_; }
  // Target surfel spacing of a body (median nearest-neighbour distance at rest).
  double spacing(std::size_t body) const { return ctx_.spacing[body]; }

  // What it carries from frame to frame (sim/state_archive.h), for checkpoints: the surfels and
  // their anchors; the rest is set up from the rest state or measured anew each frame.
  template <class A>
  void state(A& a) {
    a(track_);
  }

 private:
  // Per-surfel arrays, one entry per surfel of `surfels` and in its order.
  struct Track {
    Surfels surfels;
    // Rest anchor m_s and rest axes (current = F_s * rest axes), and the phyxels followed.
    std::vector<Vec3> anchor, anchor_u, anchor_v;
    std::vector<BindingRow> row;
    std::vector<std::uint8_t> implicit_left;  // frames left on the implicit surface
    // phi and the kernel sum at the centre at binding (the reference of the distance cue and
    // of the inside test, which fire on their change only).
    std::vector<double> phi_ref, weight_ref;
    std::vector<std::uint8_t> anchor_state;  // AnchorState
    // The squared smallest and largest stretch of the tangent plane (current axes against the
    // anchor axes) when the surfel was last checked for gaps and crowding; it is checked again
    // once it has stretched or compressed by another `kStretchStep`.
    std::vector<double> checked_min, checked_max;
    // This frame's: stretch, SurfelState for the resampler, blended clearly (stays implicit).
    std::vector<double> stretch_min, stretch_max;
    std::vector<std::uint8_t> touched, blended;

    std::size_t size() const { return surfels.size(); }
    template <class A>
    void state(A& a) {
      a(surfels, anchor, anchor_u, anchor_v, row, implicit_left, phi_ref, weight_ref, anchor_state,
        checked_min, checked_max, stretch_min, stretch_max, touched, blended);
    }
    void resize(std::size_t n);
    // Keeps surfel s where keep[s] != 0, in order (every array).
    void compact(const std::vector<std::uint8_t>& keep);
    // After resampling (surfels and touched already follow it): the binding arrays keep the
    // surfels with origin >= 0 (a prefix, in order) and grow for the new ones.
    void follow(const std::vector<std::int32_t>& origin);
  };
  // Per surfel: whether its anchor lies on the rest surface.
  enum AnchorState : std::uint8_t { kOffRest = 0, kOnRest = 1, kNoRest = 2 };

  // What the measure phase finds at the member phyxels this frame.
  struct Measure {
    std::vector<Vec3> now;  // current positions
    std::vector<NeighborhoodShape> shapes;
    std::vector<double> change, boundary;
    std::vector<std::uint8_t> near_other;  // another body's phyxel within the kernel
  };
  // What classify decides per surfel: removed (1 inside or off the surface, 2 hidden),
  // projected (1 partly, 2 at least half), warm (some of its phyxels are molten).
  struct Marks {
    std::vector<std::uint8_t> drop, projected, warm;
  };
  // The cues of one surfel, weighted over its phyxels.
  struct Cues {
    double change = 0, change_max = 0, liquid = 0;
    bool contact = false;  // another body's phyxels reach the surfel's phyxels
  };

  // Construction.
  void select_members(const Phyxels& p, const std::vector<std::size_t>& body_begin,
                      const std::vector<std::uint8_t>& selected);
  void calibrate_body(const Phyxels& p, const std::vector<std::size_t>& body_begin, std::size_t b,
                      double* surface_radius);
  void keep_rest_surface();
  void find_seed_exempt(const std::vector<Vec3>& now);
  void bind_rest(const Phyxels& p);

  // The phases of update().
  void displace_all(const Phyxels& p, std::span<const Vec3> rest,
                    const std::vector<Mat3>& gradients);
  Measure measure(const Phyxels& p);
  Marks classify(const Phyxels& p, std::span<const Vec3> rest, const std::vector<Mat3>& gradients,
                 const Measure& m);
  void drop_hidden(Marks& marks);
  void remove_dropped(const Marks& marks);
  // `origin` (the surfels' indices before) follows the surfels through it.
  void resample(const Phyxels& p, const Measure& m, std::vector<std::int32_t>& origin);
  void reanchor(const Phyxels& p, std::span<const Vec3> rest, const std::vector<Mat3>& gradients,
                const std::vector<std::int32_t>& origin);

  // Per surfel.
  Cues cues(const Phyxels& p, std::size_t s, const Measure& m) const;
  void return_to_rest(const Phyxels& p, std::span<const Vec3> rest,
                      const std::vector<Mat3>& gradients, std::size_t s);
  // Blends surfel s towards the implicit surface, or marks it for removal.
  void blend(std::size_t s, const Cues& c, Marks& marks);
  // Weights and rest anchor of surfel s at its centre: from the rest positions (at the start)
  // or from the current ones (re-anchoring), with the current gradients `f`.
  void bind(const Phyxels& p, std::span<const Vec3> rest_pos, std::size_t s, const PointHash& hash,
            bool rest, const std::vector<Mat3>* f);
  // Moves surfel s to the body of its strongest phyxel among those it may fuse with; false
  // when no phyxel support reaches it.
  bool adopt_body(const Phyxels& p, std::size_t s, const PointHash& hash);
  void set_reference(std::size_t s);
  std::vector<double> boundaryness(const std::vector<NeighborhoodShape>& shapes) const;
  // Neighbourhood shape of every member among the phyxels of its own body (a solid body
  // pressed against another keeps its own free surface).
  std::vector<NeighborhoodShape> own_shapes(const std::vector<Vec3>& now) const;
  // Projection of the rest-space point `a` (body `body`) onto the rest surfels' surface
  // (weighted centroid and normal of those within `radius`): false where none is near.
  bool project_to_rest(const Vec3& a, std::uint16_t body, double radius, Vec3* x, Vec3* n) const;
  // Displaced centre, axes and tangent stretch of surfel s from its anchor.
  void displace(const Phyxels& p, std::span<const Vec3> rest, const std::vector<Mat3>& gradients,
                std::size_t s);

  MultiSurfaceSettings settings_;
  std::vector<std::uint32_t> members_;     // global indices of the phyxels used, ascending
  std::vector<std::int32_t> local_;        // global -> local index, -1 if not a member
  std::vector<double> shape_radius_;       // per member: neighbourhood radius of the measure
  std::vector<NeighborhoodShape> shape0_;  // per member: neighbourhood shape at the start
  // ... among the phyxels of every body (the reference of molten phyxels, which fuse).
  std::vector<NeighborhoodShape> joint_shape0_;
  double support_max_ = 0;  // largest phyxel support among the members
  ImplicitSurface field_;
  ResampleContext ctx_;
  Track track_;
  std::vector<double> boundary0_;  // per member: boundary-ness at the start
  // The rest surfels (rest positions and normals, and a hash over them): the surface anchors
  // return to once the topology is back at rest.
  Surfels rest_;
  std::vector<Vec3> rest_normal_;
  PointHash rest_hash_;
  std::vector<std::uint8_t> seed_exempt_;  // per member: see find_seed_exempt
  std::vector<std::uint8_t> left_scratch_;
  SurfaceUpdateStats stats_;
};

}  // namespace pba
