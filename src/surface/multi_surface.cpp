#include "surface/multi_surface.h"

#include <algorithm>
#include <chrono>

#include "sim/kernel.h"
#include "sim/point_index.h"
#include "util/error.h"

namespace pba {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

double smoothstep(double lo, double hi, double x) {
  const double t = std::clamp((x - lo) / (hi - lo), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

// Squared singular values (smallest, largest) of the map from the tangent axes (a, b) to
// (fa, fb): the eigenvalues of G0^-1 G with the Gram matrices G0 of (a, b) and G of (fa, fb).
std::pair<double, double> tangent_stretch(const Vec3& a, const Vec3& b, const Vec3& fa,
                                          const Vec3& fb) {
  const double g00 = a.dot(a), g01 = a.dot(b), g11 = b.dot(b);
  const double h00 = fa.dot(fa), h01 = fa.dot(fb), h11 = fb.dot(fb);
  const double det0 = g00 * g11 - g01 * g01;
  if (!(det0 > 0)) return {1.0, 1.0};
  // M = G0^-1 G; its trace and determinant.
  const double tr = (g11 * h00 - 2 * g01 * h01 + g00 * h11) / det0;
  const double det = (h00 * h11 - h01 * h01) / det0;
  const double disc = std::sqrt(std::max(0.0, 0.25 * tr * tr - det));
  return {0.5 * tr - disc, 0.5 * tr + disc};
}

// Relative stretch (per length) after which a displaced surfel is checked again for gaps
// around it and for crowding; and the change of the topology measure (max over a surfel's
// phyxels) below which, with no other cue, a displaced surfel is not looked at at all.
constexpr double kStretchStep = 1.1;
constexpr double kQuietChange = 0.09;

// Corrections of the per-phyxel surface radius at the start (see the constructor).
constexpr int kCalibrationSteps = 3;

// Fraction of the relative kernel sum at the rest surface below which phi = 0 is a spurious
// sheet at the edge of the kernels' reach (ResampleContext::stray_fill).
constexpr double kStrayFill = 0.3;

// Growth of a surfel's kernel sum over its own at binding that marks it as carried inside.
constexpr double kInsideGrowth = 1.3;

// A displaced surfel within kHiddenReach spacings of an implicit one (blend weight >= 0.5),
// facing the same side and more than kHiddenDepth spacings behind its plane, is hidden by the
// implicit surface.
constexpr double kHiddenReach = 1.5, kHiddenDepth = 0.25;

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

MultiSurface::MultiSurface(const Phyxels& p, const std::vector<std::size_t>& body_begin,
                           const Surfels& rest, const std::vector<std::uint8_t>& selected,
                           MultiSurfaceSettings settings)
    : settings_(settings), field_({}, {}) {
  const std::size_t bodies = body_begin.size() - 1;
  local_.assign(p.size(), -1);
  std::vector<double> kernel;
  for (std::size_t b = 0; b < bodies; ++b) {
    if (b >= selected.size() || !selected[b]) continue;
    std::vector<double> spacing(p.mean_spacing.begin() + body_begin[b],
                                p.mean_spacing.begin() + body_begin[b + 1]);
    const double cap = settings_.max_kernel_spacing * median(spacing);
    for (std::size_t j = body_begin[b]; j < body_begin[b + 1]; ++j) {
      local_[j] = static_cast<std::int32_t>(members_.size());
      members_.push_back(static_cast<std::uint32_t>(j));
      kernel.push_back(settings_.kernel_factor * std::min(p.mean_spacing[j], cap));
    }
  }
  for (std::uint32_t j : members_)
    shape_radius_.push_back(settings_.measure_factor * p.mean_spacing[j]);
  field_ = ImplicitSurface(kernel, std::vector<double>(members_.size(), 0.0));
  {
    std::vector<std::uint16_t> group(members_.size());
    for (std::size_t l = 0; l < members_.size(); ++l)
      group[l] = static_cast<std::uint16_t>(p.body[members_[l]]);
    field_.set_groups(std::move(group));
  }

  for (std::size_t s = 0; s < rest.size(); ++s) {
    if (rest.body[s] >= selected.size() || !selected[rest.body[s]]) continue;
    surfels_.center.push_back(rest.center[s]);
    surfels_.axis_u.push_back(rest.axis_u[s]);
    surfels_.axis_v.push_back(rest.axis_v[s]);
    surfels_.color.push_back(rest.color[s]);
    surfels_.body.push_back(rest.body[s]);
  }

  std::vector<Vec3> now(members_.size()), rest_pos(members_.size());
  for (std::size_t l = 0; l < members_.size(); ++l) {
    now[l] = p.position[members_[l]];
    rest_pos[l] = p.rest[members_[l]];
    support_max_ = std::max(support_max_, p.support[members_[l]]);
  }
  field_.update(now);

  // Per body: target spacing, mean colour, and the surface radius that puts phi = 0 through
  // the rest surfels (median of |x - xbar| over them).
  ctx_.spacing.assign(bodies, 0.0);
  ctx_.mean_color.assign(bodies, Color(0.5f, 0.5f, 0.5f));
  ctx_.inside_weight.assign(bodies, INFINITY);
  ctx_.inside_fill.assign(bodies, INFINITY);
  ctx_.stray_fill.assign(bodies, 0.0);
  ctx_.other_depth = settings_.other_depth;
  std::vector<double> radius_of_body(bodies, 0.0);
  for (std::size_t b = 0; b < bodies; ++b) {
    if (b >= selected.size() || !selected[b]) continue;
    std::vector<Vec3> pts;
    Color sum = Color::Zero();
    for (std::size_t s = 0; s < surfels_.size(); ++s)
      if (surfels_.body[s] == b) pts.push_back(surfels_.center[s]), sum += surfels_.color[s];
    if (pts.size() < 2) continue;
    ctx_.mean_color[b] = sum / static_cast<float>(pts.size());
    PointIndex index(pts);
    std::vector<double> nn(pts.size()), dist(pts.size()), w_surface(pts.size()),
        f_surface(pts.size());
    for (std::size_t k = 0; k < pts.size(); ++k) {
      nn[k] = index.nearest_distances(pts[k], 1, k).front();
      const FieldSample f =
          field_.evaluate(pts[k], FieldFilter::own(static_cast<int>(b)));  // radius 0: |x - xbar|
      dist[k] = f.defined ? f.value : 0.0;
      w_surface[k] = f.weight;
      f_surface[k] = f.fill;
    }
    ctx_.spacing[b] = median(nn);
    radius_of_body[b] = median(dist);
    // Interior kernel sum: the upper decile over the body's phyxels (the deep ones).
    std::vector<double> w_inside, f_inside;
    for (std::size_t j = body_begin[b]; j < body_begin[b + 1]; ++j) {
      const FieldSample f = field_.evaluate(p.position[j], FieldFilter::own(static_cast<int>(b)));
      w_inside.push_back(f.weight);
      f_inside.push_back(f.fill);
    }
    std::sort(w_inside.begin(), w_inside.end());
    std::sort(f_inside.begin(), f_inside.end());
    const double wi = w_inside[w_inside.size() * 9 / 10], ws = median(w_surface);
    ctx_.inside_weight[b] = ws + settings_.inside_fraction * (wi - ws);
    const double fi = f_inside[f_inside.size() * 9 / 10], fs = median(f_surface);
    ctx_.inside_fill[b] = fs + settings_.inside_fraction * (fi - fs);
    ctx_.stray_fill[b] = kStrayFill * fs;
  }
  for (double& sp : ctx_.spacing)
    if (sp <= 0) sp = *std::max_element(ctx_.spacing.begin(), ctx_.spacing.end());
  rest_ = surfels_;
  rest_normal_.resize(rest_.size());
  for (std::size_t s = 0; s < rest_.size(); ++s) rest_normal_[s] = surfel_normal(rest_, s);
  if (!ctx_.spacing.empty())
    rest_hash_.build(
        rest_.center,
        std::max(settings_.rest_reach * *std::max_element(ctx_.spacing.begin(), ctx_.spacing.end()),
                 1e-9));
  std::vector<double> r(members_.size());
  for (std::size_t l = 0; l < members_.size(); ++l) r[l] = radius_of_body[p.body[members_[l]]];
  field_.set_surface_radius(r);
  // Local calibration: a few smoothed corrections r_j += mean of phi at the rest surfels within
  // h_j, so that phi = 0 runs through the rest surface locally, not only on average. Then the
  // implicit and the displaced surfels meet without a step where the implicit surface takes
  // over part of an object (a step casts shadow bands under grazing light).
  if (!surfels_.center.empty()) {
    const PointHash rest_surfels(surfels_.center, std::max(field_.max_kernel_radius(), 1e-9));
    std::vector<double> residual(surfels_.size());
    for (int it = 0; it < kCalibrationSteps; ++it) {
#pragma omp parallel for schedule(static)
      for (std::ptrdiff_t s = 0; s < static_cast<std::ptrdiff_t>(surfels_.size()); ++s) {
        const FieldSample f =
            field_.evaluate(surfels_.center[s], FieldFilter::own(surfels_.body[s]));
        residual[s] = f.defined ? f.value : 0.0;
      }
#pragma omp parallel for schedule(static)
      for (std::ptrdiff_t l = 0; l < static_cast<std::ptrdiff_t>(members_.size()); ++l) {
        const double h = field_.kernel_radius()[l], h2 = h * h;
        double sum = 0, weight = 0;
        rest_surfels.for_each_within(now[l], h, [&](std::uint32_t s, double d2) {
          const double q = 1 - d2 / h2, w = q * q * q;
          sum += w * residual[s];
          weight += w;
        });
        const double body_r = radius_of_body[p.body[members_[l]]];
        if (weight > 0) r[l] = std::clamp(r[l] + sum / weight, 0.25 * body_r, 2.0 * body_r);
      }
      field_.set_surface_radius(r);
    }
  }

  shape0_ = own_shapes(now);
  if (field_.several_groups()) joint_shape0_ = neighborhood_shapes(field_.hash(), shape_radius_);
  boundary0_ = boundaryness(shape0_);
  // Boundary phyxels whose seed the rest surfels do not cover (phi = 0 of the coarse cloud
  // lies off the rest surface there: a neck, an ear): never seeded while unchanged.
  seed_exempt_.assign(members_.size(), 0);
  {
    const PointHash rest_surfels(surfels_.center, std::max(support_max_, 1e-9));
    for (std::size_t l = 0; l < members_.size(); ++l) {
      if (boundary0_[l] < 0.5 || shape0_[l].outward.squaredNorm() == 0) continue;
      const double rk = field_.kernel_radius()[l];
      seed_exempt_[l] = !rest_surfels.any_within(now[l] + 0.25 * rk * shape0_[l].outward, 0.5 * rk);
    }
  }

  // Rest anchors: the rest surfels themselves, weights as in SurfelDeformer.
  const std::size_t n = surfels_.size();
  anchor_ = surfels_.center;
  anchor_u_ = surfels_.axis_u;
  anchor_v_ = surfels_.axis_v;
  row_phyxel_.assign(n * kRow, 0);
  row_weight_.assign(n * kRow, 0.0);
  row_count_.assign(n, 0);
  implicit_left_.assign(n, 0);
  phi_ref_.assign(n, 0.0);
  weight_ref_.assign(n, 0.0);
  anchor_state_.assign(n, kOnRest);
  checked_min_.assign(n, 1.0);
  checked_max_.assign(n, 1.0);
  const PointHash rest_hash(rest_pos, std::max(support_max_, 1e-9));
#pragma omp parallel for schedule(dynamic, 256)
  for (std::ptrdiff_t s = 0; s < static_cast<std::ptrdiff_t>(n); ++s)
    bind(p, p.rest, s, rest_hash, true, nullptr);
}

std::vector<NeighborhoodShape> MultiSurface::own_shapes(const std::vector<Vec3>& now) const {
  // The members of a body are contiguous (the constructor adds them body by body).
  if (!field_.several_groups()) return neighborhood_shapes(field_.hash(), shape_radius_);
  std::vector<NeighborhoodShape> out(members_.size());
  std::size_t begin = 0;
  const double cell = std::max(field_.max_kernel_radius(), 1e-9);
  while (begin < members_.size()) {
    std::size_t end = begin;
    while (end < members_.size() && field_.group(end) == field_.group(begin)) ++end;
    const std::span<const Vec3> pts(now.data() + begin, end - begin);
    const std::vector<double> radius(shape_radius_.begin() + begin, shape_radius_.begin() + end);
    const std::vector<NeighborhoodShape> body = neighborhood_shapes(PointHash(pts, cell), radius);
    std::copy(body.begin(), body.end(), out.begin() + begin);
    begin = end;
  }
  return out;
}

std::vector<double> MultiSurface::boundaryness(const std::vector<NeighborhoodShape>& shapes) const {
  std::vector<double> b(shapes.size());
  for (std::size_t l = 0; l < shapes.size(); ++l)
    b[l] = pba::boundaryness(shapes[l].isotropy, settings_.interior_isotropy,
                             settings_.boundary_isotropy);
  return b;
}

void MultiSurface::bind(const Phyxels& p, std::span<const Vec3> rest_pos, std::size_t s,
                        const PointHash& hash, bool rest, const std::vector<Mat3>* f) {
  // Poly6 of the phyxel's support, the strongest kRow of the surfel's own body (in index
  // order), as SurfelDeformer does.
  const Vec3 x = surfels_.center[s];
  std::vector<std::pair<std::uint32_t, double>> row;
  if (!rest) {
    anchor_state_[s] = kOffRest;
    // A surfel made on the implicit surface where bodies touch may lie on the other body: it
    // belongs to the body of its strongest phyxel (or it would be carried off with the wrong
    // one when they part, a stray splat in the air).
    // Only to a body it fuses with: a solid body's surfels stay on it.
    double best = 0;
    std::uint16_t body = surfels_.body[s];
    const FieldFilter own = FieldFilter::own(body);
    hash.for_each_within(x, support_max_, [&](std::uint32_t l, double d2) {
      if (!field_.includes(l, own)) return;
      const std::uint32_t j = members_[l];
      const double w = poly6_kernel(d2, p.support[j]);
      if (w > best || (w == best && w > 0 && p.body[j] < body))
        best = w, body = static_cast<std::uint16_t>(p.body[j]);
    });
    if (best <= 0) {  // beyond every support: removed at the next update
      row_count_[s] = 0;
      anchor_[s] = x, anchor_u_[s] = surfels_.axis_u[s], anchor_v_[s] = surfels_.axis_v[s];
      return;
    }
    if (body != surfels_.body[s])
      surfels_.body[s] = body, surfels_.color[s] = ctx_.mean_color[body];
  }
  hash.for_each_within(x, support_max_, [&](std::uint32_t l, double d2) {
    const std::uint32_t j = members_[l];
    if (p.body[j] != surfels_.body[s]) return;
    const double w = poly6_kernel(d2, p.support[j]);
    if (w > 0) row.emplace_back(j, w);
  });
  if (static_cast<int>(row.size()) > kRow) {
    std::nth_element(row.begin(), row.begin() + kRow, row.end(), [](auto& a, auto& c) {
      return a.second > c.second || (a.second == c.second && a.first < c.first);
    });
    row.resize(kRow);
  }
  if (row.empty()) {  // beyond every support: follow the nearest phyxel of the body
    double best = INFINITY;
    std::uint32_t bj = 0;
    for (std::size_t l = 0; l < members_.size(); ++l) {
      const std::uint32_t j = members_[l];
      if (p.body[j] != surfels_.body[s]) continue;
      const double d = (hash.point(l) - x).squaredNorm();
      if (d < best) best = d, bj = j;
    }
    row.emplace_back(bj, 1.0);
  }
  std::sort(row.begin(), row.end());
  double sum = 0;
  for (const auto& [j, w] : row) sum += w;
  row_count_[s] = static_cast<std::uint8_t>(row.size());
  for (std::size_t k = 0; k < row.size(); ++k) {
    row_phyxel_[s * kRow + k] = row[k].first;
    row_weight_[s * kRow + k] = row[k].second / sum;
  }
  const FieldSample here = field_.evaluate(x, FieldFilter::own(surfels_.body[s]));
  phi_ref_[s] = here.defined ? here.value : 0.0;
  weight_ref_[s] = here.fill;
  if (rest) return;
  // Anchor: invert x = sum_j w_j (x_j + F_j (m - X_j)) for m, and the axes by F_s^-1.
  Mat3 fs = Mat3::Zero();
  Vec3 c = Vec3::Zero(), u = Vec3::Zero();
  for (std::size_t k = 0; k < row.size(); ++k) {
    const double w = row_weight_[s * kRow + k];
    const std::uint32_t j = row[k].first;
    fs += w * (*f)[j];
    c += w * (p.position[j] - (*f)[j] * rest_pos[j]);
    u += w * (p.position[j] - rest_pos[j]);
  }
  if (std::abs(fs.determinant()) > 1e-6) {
    const Mat3 inv = fs.inverse();
    anchor_[s] = inv * (x - c);
    anchor_u_[s] = inv * surfels_.axis_u[s];
    anchor_v_[s] = inv * surfels_.axis_v[s];
  } else {  // degenerate gradient: translation only
    anchor_[s] = x - u;
    anchor_u_[s] = surfels_.axis_u[s];
    anchor_v_[s] = surfels_.axis_v[s];
  }
}

bool MultiSurface::project_to_rest(const Vec3& a, std::uint16_t body, double radius, Vec3* x,
                                   Vec3* n) const {
  // Three steps onto the plane of the weighted centroid and normal of the nearby rest
  // surfels: the first over `radius` (to find the surface), then over 1.5 spacings (a wide
  // neighbourhood's centroid lies inside a curved surface by about r^2 / 2R).
  Vec3 y = a, normal = Vec3::Zero();
  bool found = false;
  for (int it = 0; it < 3; ++it) {
    const double r = it == 0 ? radius : std::min(radius, 1.5 * ctx_.spacing[body]), r2 = r * r;
    double w_sum = 0;
    Vec3 c = Vec3::Zero(), nm = Vec3::Zero();
    rest_hash_.for_each_within(y, r, [&](std::uint32_t j, double d2) {
      if (rest_.body[j] != body) return;
      const double q = 1 - d2 / r2, w = q * q * q;
      w_sum += w;
      c += w * rest_.center[j];
      nm += w * rest_normal_[j];
    });
    if (w_sum <= 0 || nm.squaredNorm() == 0) {
      if (it == 0) return false;
      break;
    }
    c /= w_sum;
    normal = nm.normalized();
    y -= (y - c).dot(normal) * normal;
    found = true;
  }
  *x = y;
  *n = normal;
  return found;
}

void MultiSurface::displace(const Phyxels& p, std::span<const Vec3> rest,
                            const std::vector<Mat3>& gradients, std::size_t s) {
  Vec3 u = Vec3::Zero();
  Mat3 fs = Mat3::Zero();
  for (int k = 0; k < row_count_[s]; ++k) {
    const std::uint32_t j = row_phyxel_[s * kRow + k];
    const double w = row_weight_[s * kRow + k];
    const Mat3& fj = gradients[j];
    const Vec3 uj = p.position[j] - rest[j];
    u += w * (uj + (fj - Mat3::Identity()) * (anchor_[s] - rest[j]));
    fs += w * fj;
  }
  surfels_.center[s] = anchor_[s] + u;
  surfels_.axis_u[s] = fs * anchor_u_[s];
  surfels_.axis_v[s] = fs * anchor_v_[s];
  std::tie(stretch_min_[s], stretch_max_[s]) =
      tangent_stretch(anchor_u_[s], anchor_v_[s], surfels_.axis_u[s], surfels_.axis_v[s]);
}

void MultiSurface::update(const Phyxels& p, std::span<const Vec3> rest,
                          const std::vector<Mat3>& gradients) {
  PBA_CHECK_EQ(gradients.size(), p.size());
  PBA_CHECK_EQ(rest.size(), p.size());
  stats_ = {};
  const std::size_t m = members_.size();

  // 1. Displacement from the anchors, as SurfelDeformer:
  //    u_s = sum_j w_sj (u_j + (F_j - I)(m_s - X_j)), axes mapped by F_s = sum_j w_sj F_j.
  auto t = Clock::now();
  std::vector<Vec3> now(m);
  for (std::size_t l = 0; l < m; ++l) now[l] = p.position[members_[l]];
  const std::size_t n = surfels_.size();
  stretch_min_.resize(n);
  stretch_max_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t s = 0; s < static_cast<std::ptrdiff_t>(n); ++s)
    displace(p, rest, gradients, s);
  stats_.displacement_s = since(t);

  // 2. Implicit surface and topological change at the phyxels; projection and blend.
  t = Clock::now();
  // Molten phyxels fuse with other bodies: their field and neighbourhood span every body.
  std::vector<std::uint8_t> fusing(m, 0);
  if (!p.liquid_fraction.empty())
    for (std::size_t l = 0; l < m; ++l) fusing[l] = p.liquid_fraction[members_[l]] > 0;
  const bool any_fusing = std::any_of(fusing.begin(), fusing.end(), [](auto f) { return f; });
  field_.set_fusing(fusing);
  field_.update(now);
  std::vector<NeighborhoodShape> shapes = own_shapes(now);
  std::vector<double> change(m);
  for (std::size_t l = 0; l < m; ++l) change[l] = shape_change(shapes[l], shape0_[l]);
  std::vector<std::uint8_t> near_other(m, 0);  // another body's phyxel within the kernel
  if (field_.several_groups()) {
    if (any_fusing) {
      const std::vector<NeighborhoodShape> joint =
          neighborhood_shapes(field_.hash(), shape_radius_);
      for (std::size_t l = 0; l < m; ++l)
        if (fusing[l]) shapes[l] = joint[l], change[l] = shape_change(joint[l], joint_shape0_[l]);
    }
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t l = 0; l < static_cast<std::ptrdiff_t>(m); ++l) {
      const std::uint32_t body = p.body[members_[l]];
      field_.hash().for_each_within(now[l], field_.kernel_radius()[l],
                                    [&](std::uint32_t k, double) {
                                      near_other[l] = near_other[l] || p.body[members_[k]] != body;
                                    });
    }
  }
  const std::vector<double> boundary = boundaryness(shapes);
  std::vector<std::uint8_t> drop(n, 0), touched(n, 0), blended_now(n, 0), projected(n, 0);
  std::vector<std::uint8_t> warm(n, 0);  // some of the surfel's phyxels are molten
  std::vector<std::int32_t> origin(n);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::ptrdiff_t s = 0; s < static_cast<std::ptrdiff_t>(n); ++s) {
    double tau = 0, liquid = 0, change_max = 0;
    bool contact = false;  // another body's phyxels reach the surfel's phyxels
    for (int k = 0; k < row_count_[s]; ++k) {
      const std::uint32_t j = row_phyxel_[s * kRow + k];
      const double w = row_weight_[s * kRow + k];
      contact = contact || near_other[local_[j]];
      tau += w * change[local_[j]];
      change_max = std::max(change_max, change[local_[j]]);
      if (!p.liquid_fraction.empty()) liquid += w * p.liquid_fraction[j];
    }
    warm[s] = liquid > 0;
    if (row_count_[s] == 0) {  // bound to no phyxel: off the material
      drop[s] = 1;
      continue;
    }
    // Back at rest after a re-anchoring (a contact over): the anchor returns to the rest
    // surface, a few frames at `rest_rate`, the last step whole.
    if (anchor_state_[s] == kOffRest && implicit_left_[s] == 0 && liquid == 0 &&
        tau < settings_.change_low) {
      const std::uint16_t body = surfels_.body[s];
      const double sp = ctx_.spacing[body], reach = settings_.rest_reach * sp;
      Vec3 x, nr;
      if (!project_to_rest(anchor_[s], body, reach, &x, &nr) || (x - anchor_[s]).norm() > reach) {
        anchor_state_[s] = kNoRest;  // no rest counterpart (a tear, a lasting merge)
      } else {
        const Vec3 d = x - anchor_[s];
        const bool done = d.norm() <= 0.25 * sp;
        const double step = done ? 1.0 : settings_.rest_rate;
        const Vec3 na = anchor_u_[s].cross(anchor_v_[s]);
        const double r = std::sqrt(anchor_u_[s].norm() * anchor_v_[s].norm());
        Vec3 nb = na.squaredNorm() > 0 ? Vec3((1 - step) * na.normalized() + step * nr) : nr;
        if (nb.squaredNorm() < 1e-12) nb = nr;
        anchor_[s] += step * d;
        tangent_axes(nb.normalized(), r, &anchor_u_[s], &anchor_v_[s]);
        if (done) anchor_state_[s] = kOnRest;
        displace(p, rest, gradients, s);
        // Its new place is where it is bound (the reference of the distance and inside cues).
        const FieldSample here = field_.evaluate(surfels_.center[s], FieldFilter::own(body));
        phi_ref_[s] = here.defined ? here.value : 0.0;
        weight_ref_[s] = here.fill;
        touched[s] = kChanged;  // checked for crowding against its neighbours
      }
    }
    const double step2 = kStretchStep * kStretchStep;
    const bool stretched =
        stretch_max_[s] > step2 * checked_max_[s] || stretch_min_[s] * step2 < checked_min_[s];
    if (stretched) touched[s] = kChanged;
    // Far from any change (no phyxel of the surfel changed its neighbourhood, nothing melted,
    // not on the implicit surface lately) the displaced surfel is kept as it is.
    if (change_max < kQuietChange && liquid < 0.5 * settings_.liquid_low &&
        implicit_left_[s] == 0 && !contact)
      continue;
    const Vec3 xd = surfels_.center[s];
    const FieldFilter own = FieldFilter::own(surfels_.body[s]);
    const FieldSample f = field_.evaluate(xd, own);
    const double h = field_.max_kernel_radius();
    const double moved = std::abs(f.value - phi_ref_[s]);
    // A displaced splat of partly molten material turned against the outside (a slumped
    // region carries rest normals): the displacement field is broken there. (Not on solid
    // parts: on a thin ear x - xbar is no guide to the outside.)
    const double facing = f.defined ? surfel_normal(surfels_, s).dot(f.outward) : 1.0;
    const double measured = std::max(
        {smoothstep(settings_.change_low, settings_.change_high, tau),
         smoothstep(settings_.liquid_low, settings_.liquid_high, liquid),
         f.defined ? smoothstep(settings_.distance_low * h, settings_.distance_high * h, moved)
                   : 1.0,
         liquid > 0 && facing < settings_.facing_low ? 1.0 : 0.0});
    blended_now[s] = measured >= 0.5;  // clearly changed: stays implicit for a while
    const double a = implicit_left_[s] > 0 ? 1.0 : measured;
    // Left inside merged material, or beyond the reach of every phyxel: the fill step
    // restores the surface where it is missing.
    // (A surfel of a concave rest region, a neck, starts above the inside level: it counts as
    // inside only once its kernel sum has grown well beyond its own.)
    // Inside another body: its own phyxels' field, not the surfel's (two bodies that touch
    // meet at their surfaces, where the fill of either is half its interior value).
    const bool in_other =
        contact && f.foreign &&
        ctx_.inside_other(field_.evaluate(xd, FieldFilter::other_than(surfels_.body[s])),
                          surfels_.body[s]);
    if (!f.defined || in_other ||
        (ctx_.inside(f, surfels_.body[s]) && f.fill > kInsideGrowth * weight_ref_[s])) {
      drop[s] = 1;
      continue;
    }
    if (a <= 0) continue;
    Vec3 xp = xd;
    FieldSample at;
    if (!field_.project(xp, &at, own) || ctx_.off_surface(at, surfels_.body[s])) {
      drop[s] = a > 0.2;  // torn off the surface: the fill step replaces it
      continue;
    }
    // A partial blend (the edge of a changed region) is made from the displaced position every
    // frame, not accumulated through re-anchoring (repeated, any weight converges to the
    // implicit surface and the blend zone shrinks to a step): the surfel keeps its anchor.
    touched[s] = a < 1 ? kChanged : kMoved;
    projected[s] = a >= 0.5 ? 2 : 1;
    surfels_.center[s] = (1 - a) * xd + a * xp;
    const Vec3 nd = surfel_normal(surfels_, s), np = at.outward;
    const Vec3 nb = ((1 - a) * nd + a * np).normalized();
    const double r = std::min(std::sqrt(surfels_.axis_u[s].norm() * surfels_.axis_v[s].norm()),
                              settings_.resample.max_radius * ctx_.spacing[surfels_.body[s]]);
    tangent_axes(nb, r, &surfels_.axis_u[s], &surfels_.axis_v[s]);
  }
  // A displaced surfel of partly molten material just behind the implicit surface where that
  // took over (the edge of the molten skirt) is hidden, but where the implicit splats leave it
  // visible it lies in their shadow: dark speckled patches (the band along the wax bunny's
  // waist, the dimple on its tail). It is removed; the implicit surfels in front cover it.
  // (Not on solid material, nor partial blends: on elastic blobs in contact that left a fin of
  // splats in the gap for a frame when they parted.)
  {
    std::vector<Vec3> cover;
    std::vector<std::uint32_t> cover_of;
    for (std::size_t s = 0; s < n; ++s)
      if (projected[s] == 2 && !drop[s])
        cover.push_back(surfels_.center[s]), cover_of.push_back(static_cast<std::uint32_t>(s));
    if (!cover.empty()) {
      const double reach =
          kHiddenReach * *std::max_element(ctx_.spacing.begin(), ctx_.spacing.end());
      const PointHash cover_hash(cover, reach);
#pragma omp parallel for schedule(dynamic, 256)
      for (std::ptrdiff_t s = 0; s < static_cast<std::ptrdiff_t>(n); ++s) {
        if (projected[s] || drop[s] || !warm[s] || row_count_[s] == 0) continue;
        const double sp = ctx_.spacing[surfels_.body[s]];
        const Vec3 x = surfels_.center[s], nd = surfel_normal(surfels_, s);
        bool hidden = false;
        cover_hash.for_each_within(x, kHiddenReach * sp, [&](std::uint32_t c, double) {
          const std::uint32_t o = cover_of[c];
          const Vec3 no = surfel_normal(surfels_, o);
          hidden = hidden || (no.dot(nd) > 0 && (x - cover[c]).dot(no) < -kHiddenDepth * sp);
        });
        if (hidden) drop[s] = 2;
      }
    }
  }
  std::size_t k = 0;
  for (std::size_t s = 0; s < n; ++s) {
    stats_.removed_inside += drop[s] == 1;
    stats_.removed_hidden += drop[s] == 2;
    stats_.blended += projected[s] != 0;
    if (drop[s]) continue;
    surfels_.center[k] = surfels_.center[s];
    surfels_.axis_u[k] = surfels_.axis_u[s];
    surfels_.axis_v[k] = surfels_.axis_v[s];
    surfels_.color[k] = surfels_.color[s];
    surfels_.body[k] = surfels_.body[s];
    touched[k] = touched[s];
    origin[k] = static_cast<std::int32_t>(s);
    ++k;
  }
  for (auto* v : {&surfels_.center, &surfels_.axis_u, &surfels_.axis_v}) v->resize(k);
  surfels_.color.resize(k);
  surfels_.body.resize(k);
  touched.resize(k);
  origin.resize(k);
  stats_.projection_s = since(t);

  // 3. Resampling, seeded at boundary phyxels that may lack surface.
  t = Clock::now();
  std::vector<SurfaceSeed> seeds;
  for (std::size_t l = 0; l < m; ++l) {
    if (boundary[l] < 0.5 || shapes[l].outward.squaredNorm() == 0) continue;
    const std::uint32_t j = members_[l];
    // Only where surface is new: a phyxel that became boundary (a tear, a split) or melted.
    // At the rest boundary the displaced surfels are the surface, even where phi = 0 of the
    // coarse cloud lies off it.
    const bool melted = !p.liquid_fraction.empty() && p.liquid_fraction[j] > settings_.liquid_low;
    if (seed_exempt_[l] && change[l] < settings_.change_low && !melted) continue;
    const double r = field_.kernel_radius()[l];
    seeds.push_back(
        {now[l] + 0.25 * r * shapes[l].outward, 0.5 * r, static_cast<std::uint16_t>(p.body[j])});
  }
  stats_.resample =
      resample_surfels(surfels_, touched, origin, field_, ctx_, seeds, settings_.resample);
  stats_.resampling_s = since(t);

  // Carry the anchors of untouched surfels; re-anchor moved and new ones. In place: kept
  // surfels keep their order and only move down (origin[s] >= s, increasing), new ones are
  // at the end.
  t = Clock::now();
  const std::size_t out = surfels_.size();
  left_scratch_.resize(out);
  for (std::size_t s = 0; s < out; ++s) {
    if (origin[s] < 0) {  // new: stays implicit if seeded or split from an implicit surfel
      const std::int32_t parent = -2 - origin[s];
      const bool implicit = parent < 0 || blended_now[parent] || implicit_left_[parent] > 0;
      left_scratch_[s] = implicit ? static_cast<std::uint8_t>(settings_.implicit_frames) : 0;
    } else {
      const std::size_t o = static_cast<std::size_t>(origin[s]);
      left_scratch_[s] = blended_now[o]
                             ? static_cast<std::uint8_t>(settings_.implicit_frames)
                             : static_cast<std::uint8_t>(std::max(0, implicit_left_[o] - 1));
    }
  }
  std::swap(implicit_left_, left_scratch_);
  for (std::size_t s = 0; s < out && origin[s] >= 0; ++s) {
    const std::size_t o = static_cast<std::size_t>(origin[s]);
    PBA_CHECK(o >= s);
    if (touched[s] == kChanged) {  // checked now: the next check waits for more stretch
      checked_min_[o] = stretch_min_[o];
      checked_max_[o] = stretch_max_[o];
    }
    if (o == s) continue;
    anchor_[s] = anchor_[o], anchor_u_[s] = anchor_u_[o], anchor_v_[s] = anchor_v_[o];
    row_count_[s] = row_count_[o];
    phi_ref_[s] = phi_ref_[o], weight_ref_[s] = weight_ref_[o];
    anchor_state_[s] = anchor_state_[o];
    checked_min_[s] = checked_min_[o], checked_max_[s] = checked_max_[o];
    std::copy_n(row_phyxel_.begin() + o * kRow, kRow, row_phyxel_.begin() + s * kRow);
    std::copy_n(row_weight_.begin() + o * kRow, kRow, row_weight_.begin() + s * kRow);
  }
  for (auto* v : {&anchor_, &anchor_u_, &anchor_v_}) v->resize(out);
  row_phyxel_.resize(out * kRow);
  row_weight_.resize(out * kRow);
  row_count_.resize(out);
  for (auto* v : {&phi_ref_, &weight_ref_, &checked_min_, &checked_max_}) v->resize(out);
  anchor_state_.resize(out);
#pragma omp parallel for schedule(dynamic, 64)
  for (std::ptrdiff_t s = 0; s < static_cast<std::ptrdiff_t>(out); ++s) {
    if (touched[s] != kMoved && origin[s] >= 0) continue;
    bind(p, rest, s, field_.hash(), false, &gradients);
    // Its stretch as bound: the gradient it is anchored with maps the anchor axes onto its own.
    Mat3 fs = Mat3::Zero();
    for (int r = 0; r < row_count_[s]; ++r)
      fs += row_weight_[s * kRow + r] * gradients[row_phyxel_[s * kRow + r]];
    std::tie(checked_min_[s], checked_max_[s]) =
        tangent_stretch(anchor_u_[s], anchor_v_[s], fs * anchor_u_[s], fs * anchor_v_[s]);
  }
  stats_.displacement_s += since(t);
}

}  // namespace pba
