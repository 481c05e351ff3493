#include "surface/surfel_resampler.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <numbers>
#include <unordered_map>

namespace pba {

namespace {

// Points accepted during one fill pass, for the sequential spacing test.
class GrowingGrid {
 public:
  explicit GrowingGrid(double cell) : cell_(cell) {}
  bool any_within(const Vec3& p, double r) const {
    const Eigen::Vector3i c = cell_of(p);
    const int reach = static_cast<int>(std::ceil(r / cell_));
    for (int z = -reach; z <= reach; ++z)
      for (int y = -reach; y <= reach; ++y)
        for (int x = -reach; x <= reach; ++x) {
          const auto it = cells_.find(key(c + Eigen::Vector3i(x, y, z)));
          if (it == cells_.end()) continue;
          for (const Vec3& q : it->second)
            if ((q - p).squaredNorm() < r * r) return true;
        }
    return false;
  }
  void add(const Vec3& p) { cells_[key(cell_of(p))].push_back(p); }

 private:
  Eigen::Vector3i cell_of(const Vec3& p) const { return (p / cell_).array().floor().cast<int>(); }
  static std::uint64_t key(const Eigen::Vector3i& c) {
    const auto m = [](int v) { return static_cast<std::uint64_t>(v + (1 << 20)) & 0x1FFFFF; };
    return m(c.x()) | (m(c.y()) << 21) | (m(c.z()) << 42);
  }
  double cell_;
  std::unordered_map<std::uint64_t, std::vector<Vec3>> cells_;
};

double max_spacing(const ResampleContext& ctx) {
  return *std::max_element(ctx.spacing.begin(), ctx.spacing.end());
}

// Whether surfels i and j belong to one surface: the same body, or facing the same side (bodies
// fused into one). Two solid bodies pressed together face each other across the contact: each
// keeps its own surfels there (crowding one out left holes that showed the other's colour).
bool same_surface(const Surfels& s, std::size_t i, std::size_t j) {
  return s.body[i] == s.body[j] || surfel_normal(s, i).dot(surfel_normal(s, j)) > 0;
}

// Whether x, on the surface of `body` (`at`: its own field there), lies inside another body's
// material.
bool inside_other(const ImplicitSurface& field, const ResampleContext& ctx, const Vec3& x,
                  const FieldSample& at, std::uint16_t body) {
  return at.foreign && ctx.inside_other(field.evaluate(x, FieldFilter::other_than(body)), body);
}

void erase_marked(Surfels& s, std::vector<std::uint8_t>& touched, std::vector<std::int32_t>& origin,
                  const std::vector<std::uint8_t>& drop) {
  std::vector<std::uint8_t> keep(drop.size());
  for (std::size_t i = 0; i < drop.size(); ++i) keep[i] = !drop[i];
  compact(keep, s.center, s.axis_u, s.axis_v, s.color, s.body, touched, origin);
}

void append(Surfels& s, std::vector<std::uint8_t>& touched, std::vector<std::int32_t>& origin,
            const Vec3& x, const Vec3& n, double r, const Color& c, std::uint16_t body,
            std::int32_t parent_origin = -1) {
  Vec3 u, v;
  tangent_axes(n, r, &u, &v);
  s.center.push_back(x);
  s.axis_u.push_back(u);
  s.axis_v.push_back(v);
  s.color.push_back(c);
  s.body.push_back(body);
  touched.push_back(kMoved);
  origin.push_back(parent_origin >= 0 ? -2 - parent_origin : -1);
}

std::size_t remove_crowded(Surfels& s, std::vector<std::uint8_t>& touched,
                           std::vector<std::int32_t>& origin, const ResampleContext& ctx,
                           const ResampleSettings& set) {
  // Only moved or changed surfels can be crowded out: one that is closer than `crowded` to an
  // untouched surfel or to a lower-numbered kept candidate is removed.
  const std::size_t n = s.size();
  if (std::none_of(touched.begin(), touched.end(), [](std::uint8_t t) { return t != kUntouched; }))
    return 0;
  const PointHash hash(s.center, max_spacing(ctx));
  std::vector<std::uint8_t> candidate(n, 0);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(n); ++i) {
    if (touched[i] == kUntouched) continue;
    const double r = set.crowded * ctx.spacing[s.body[i]];
    hash.for_each_within(s.center[i], r, [&](std::uint32_t j, double) {
      if (j != static_cast<std::uint32_t>(i) && same_surface(s, i, j)) candidate[i] = 1;
    });
  }
  std::vector<std::uint8_t> drop(n, 0);
  std::size_t dropped = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!candidate[i]) continue;
    const double r = set.crowded * ctx.spacing[s.body[i]];
    bool crowded = false;
    hash.for_each_within(s.center[i], r, [&](std::uint32_t j, double) {
      crowded =
          crowded || (!drop[j] && (j < i || touched[j] == kUntouched) && same_surface(s, i, j));
    });
    drop[i] = crowded;
    dropped += crowded;
  }
  if (dropped) erase_marked(s, touched, origin, drop);
  return dropped;
}

struct Candidate {
  bool valid = false;
  Vec3 x = Vec3::Zero(), normal = Vec3::Zero();
};

// Projects `start` onto the surface; valid if it moved at most `reach` and lies on it.
Candidate project_candidate(const ImplicitSurface& field, const Vec3& start, double reach,
                            const ResampleContext& ctx, std::uint16_t body) {
  Candidate c;
  Vec3 x = start;
  FieldSample f;
  if (!field.project(x, &f, FieldFilter::own(body)) || (x - start).norm() > reach ||
      ctx.off_surface(f, body) || inside_other(field, ctx, x, f, body))
    return c;
  c.valid = true;
  c.x = x;
  c.normal = f.outward;
  return c;
}

// Whether a point is covered by a surfel of the same surface (body, or normal on the same
// side): one hash of the surfels there were, and a grid of all those added since (far fewer).
struct Coverage {
  const Surfels& s;
  const ImplicitSurface& field;
  PointHash hash;
  GrowingGrid accepted;
  Coverage(const Surfels& surfels, const ImplicitSurface& f, double cell)
      : s(surfels), field(f), hash(surfels.center, cell), accepted(cell) {}
  bool by_old(const Vec3& x, double r, std::uint16_t body, const Vec3& n) const {
    if (!field.several_groups()) return hash.any_within(x, r);
    bool hit = false;
    hash.for_each_within(x, r, [&](std::uint32_t j, double) {
      hit = hit || s.body[j] == body || surfel_normal(s, j).dot(n) > 0;
    });
    return hit;
  }
  bool any(const Vec3& x, double r, std::uint16_t body, const Vec3& n) const {
    return by_old(x, r, body, n) || accepted.any_within(x, r);
  }
};

// Seeds at uncovered boundary phyxels (the first pass of fill_gaps).
void add_seeds(Surfels& s, std::vector<std::uint8_t>& touched, std::vector<std::int32_t>& origin,
               const ImplicitSurface& field, const ResampleContext& ctx,
               const std::vector<SurfaceSeed>& seeds, const ResampleSettings& set, Coverage& cover,
               ResampleStats& stats) {
  std::vector<Candidate> seeded(seeds.size());
#pragma omp parallel for schedule(dynamic, 64)
  for (std::ptrdiff_t k = 0; k < static_cast<std::ptrdiff_t>(seeds.size()); ++k) {
    const SurfaceSeed& sd = seeds[k];
    if (cover.by_old(sd.start, sd.cover_radius, sd.body, Vec3::Zero())) continue;
    seeded[k] = project_candidate(field, sd.start, 2 * sd.cover_radius, ctx, sd.body);
    if (seeded[k].valid && cover.by_old(seeded[k].x, sd.cover_radius, sd.body, seeded[k].normal))
      seeded[k] = {};
  }
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    const Candidate& c = seeded[k];
    const double sp = ctx.spacing[seeds[k].body];
    if (!c.valid || cover.accepted.any_within(c.x, set.accept * sp)) continue;
    // Colour of the nearest surfel of the same body, else the body's mean colour.
    Color color = ctx.mean_color[seeds[k].body];
    double best = INFINITY;
    cover.hash.for_each_within(c.x, 3 * seeds[k].cover_radius, [&](std::uint32_t j, double d2) {
      if (s.body[j] == seeds[k].body && d2 < best) best = d2, color = s.color[j];
    });
    cover.accepted.add(c.x);
    append(s, touched, origin, c.x, c.normal, sp, color, seeds[k].body);
    ++stats.seeded;
  }
}

// Fills gaps; returns {created, seeded, passes}.
void fill_gaps(Surfels& s, std::vector<std::uint8_t>& touched, std::vector<std::int32_t>& origin,
               const ImplicitSurface& field, const ResampleContext& ctx,
               const std::vector<SurfaceSeed>& seeds, const ResampleSettings& set,
               ResampleStats& stats) {
  std::vector<std::uint32_t> sources;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (touched[i] != kUntouched) sources.push_back(static_cast<std::uint32_t>(i));
  const int m = set.ring_points;
  if (sources.empty() && seeds.empty()) return;
  Coverage cover(s, field, max_spacing(ctx));
  for (int pass = 0; pass < set.fill_passes && (!sources.empty() || pass == 0); ++pass) {
    const std::size_t before = s.size();
    if (pass == 0) add_seeds(s, touched, origin, field, ctx, seeds, set, cover, stats);
    // Split candidates on the tangent ring of every source surfel.
    std::vector<Candidate> ring(sources.size() * m);
#pragma omp parallel for schedule(dynamic, 256)
    for (std::ptrdiff_t k = 0; k < static_cast<std::ptrdiff_t>(sources.size()); ++k) {
      const std::uint32_t i = sources[k];
      const double sp = ctx.spacing[s.body[i]];
      const Vec3 n = surfel_normal(s, i);
      if (!n.allFinite() || s.axis_u[i].squaredNorm() == 0) continue;  // degenerate splat
      const Vec3 t1 = (s.axis_u[i] - s.axis_u[i].dot(n) * n).normalized(), t2 = n.cross(t1);
      for (int a = 0; a < m; ++a) {
        const double th = 2 * std::numbers::pi * a / m;
        const Vec3 start = s.center[i] + set.ring * sp * (std::cos(th) * t1 + std::sin(th) * t2);
        if (cover.any(start, set.accept * sp, s.body[i], n)) continue;
        Candidate c = project_candidate(field, start, sp, ctx, s.body[i]);
        if (c.valid && cover.any(c.x, set.accept * sp, s.body[i], c.normal)) c = {};
        ring[k * m + a] = c;
      }
    }
    for (std::size_t k = 0; k < sources.size(); ++k) {
      const std::uint32_t i = sources[k];
      const double sp = ctx.spacing[s.body[i]];
      for (int a = 0; a < m; ++a) {
        const Candidate& c = ring[k * m + a];
        if (!c.valid || cover.accepted.any_within(c.x, set.accept * sp)) continue;
        cover.accepted.add(c.x);
        append(s, touched, origin, c.x, c.normal, sp, s.color[i], s.body[i], origin[i]);
      }
    }
    stats.passes = pass + 1;
    stats.created += s.size() - before;
    sources.clear();
    for (std::size_t i = before; i < s.size(); ++i)
      sources.push_back(static_cast<std::uint32_t>(i));
  }
  stats.created -= std::min(stats.created, stats.seeded);
}

// Moves touched surfels apart along the surface (Jacobi steps), then back onto it.
void relax(Surfels& s, const std::vector<std::uint8_t>& touched, const ImplicitSurface& field,
           const ResampleContext& ctx, const ResampleSettings& set) {
  const std::size_t n = s.size();
  const double cell = max_spacing(ctx);
  for (int it = 0; it < set.relax_iterations; ++it) {
    const PointHash hash(s.center, cell);
    std::vector<Vec3> moved = s.center;
#pragma omp parallel for schedule(dynamic, 256)
    for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(n); ++i) {
      if (touched[i] != kMoved) continue;
      const double sp = ctx.spacing[s.body[i]], reach = 1.5 * sp;
      Vec3 push = Vec3::Zero();
      hash.for_each_within(s.center[i], reach, [&](std::uint32_t j, double d2) {
        if (j == static_cast<std::uint32_t>(i) || d2 <= 0 || !same_surface(s, i, j)) return;
        const double d = std::sqrt(d2), t = 1 - d / reach;
        push += (t * t / d) * (s.center[i] - s.center[j]);
      });
      const Vec3 nrm = surfel_normal(s, i);
      push -= push.dot(nrm) * nrm;
      push *= 0.25 * sp;
      const double len = push.norm(), cap = 0.25 * sp;
      if (len > cap) push *= cap / len;
      Vec3 x = s.center[i] + push;
      FieldSample f;
      if (field.project(x, &f, FieldFilter::own(s.body[i])) && (x - s.center[i]).norm() < sp &&
          !ctx.off_surface(f, s.body[i]) && !inside_other(field, ctx, x, f, s.body[i]))
        moved[i] = x;
    }
    s.center = std::move(moved);
  }
}

// Normals from the PCA of the neighbours (oriented by the field gradient) and coverage radii.
void reestimate(Surfels& s, const std::vector<std::uint8_t>& touched, const ImplicitSurface& field,
                const ResampleContext& ctx, const ResampleSettings& set) {
  const std::size_t n = s.size();
  const PointHash hash(s.center, max_spacing(ctx));
#pragma omp parallel for schedule(dynamic, 256)
  for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(n); ++i) {
    if (touched[i] != kMoved) continue;
    const double sp = ctx.spacing[s.body[i]];
    const Vec3 x = s.center[i];
    Vec3 m1 = Vec3::Zero();
    Mat3 m2 = Mat3::Zero();
    int count = 0;
    std::vector<double> dist;
    hash.for_each_within(x, 2.5 * sp, [&](std::uint32_t j, double d2) {
      if (!same_surface(s, static_cast<std::size_t>(i), j)) return;
      const Vec3 r = s.center[j] - x;
      m1 += r;
      m2 += r * r.transpose();
      ++count;
      if (j != static_cast<std::uint32_t>(i)) dist.push_back(d2);
    });
    Vec3 nrm = surfel_normal(s, i);
    const FieldSample f = field.evaluate(x, FieldFilter::own(s.body[i]));
    const Vec3 outward = f.defined ? f.outward : nrm;
    if (count >= 5) {
      const Vec3 mean = m1 / count;
      Eigen::SelfAdjointEigenSolver<Mat3> eig;
      eig.computeDirect(m2 / count - mean * mean.transpose());
      const Vec3 pca = eig.eigenvectors().col(0);
      nrm = pca.dot(outward) < 0 ? Vec3(-pca) : pca;
    } else {
      nrm = outward;
    }
    double r = sp;
    const std::size_t rank = static_cast<std::size_t>(set.coverage_rank);
    if (dist.size() >= rank) {
      std::nth_element(dist.begin(), dist.begin() + (rank - 1), dist.end());
      r = std::min(set.coverage_factor * std::sqrt(dist[rank - 1]), set.max_radius * sp);
    }
    tangent_axes(nrm, r, &s.axis_u[i], &s.axis_v[i]);
  }
}

}  // namespace

ResampleStats resample_surfels(Surfels& surfels, std::vector<std::uint8_t>& touched,
                               std::vector<std::int32_t>& origin, const ImplicitSurface& field,
                               const ResampleContext& ctx, const std::vector<SurfaceSeed>& seeds,
                               const ResampleSettings& s) {
  ResampleStats stats;
  if (surfels.size() == 0 && seeds.empty()) return stats;
  stats.crowded = remove_crowded(surfels, touched, origin, ctx, s);
  fill_gaps(surfels, touched, origin, field, ctx, seeds, s, stats);
  if (std::any_of(touched.begin(), touched.end(), [](std::uint8_t t) { return t == kMoved; })) {
    relax(surfels, touched, field, ctx, s);
    reestimate(surfels, touched, field, ctx, s);
  }
  return stats;
}

}  // namespace pba
