#include "surface/multi_surface.h"

#include <algorithm>
#include <chrono>

#include "sim/kernel.h"
#include "surface/surfel_binding.h"
#include "util/error.h"
#include "util/point_index.h"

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

// === Per-surfel arrays

void MultiSurface::Track::resize(std::size_t n) {
  anchor.resize(n), anchor_u.resize(n), anchor_v.resize(n);
  row.resize(n);
  implicit_left.resize(n);
  phi_ref.resize(n), weight_ref.resize(n);
  anchor_state.resize(n);
  checked_min.resize(n), checked_max.resize(n);
  stretch_min.resize(n), stretch_max.resize(n);
  touched.resize(n), blended.resize(n);
}

void MultiSurface::Track::compact(const std::vector<std::uint8_t>& keep) {
  pba::compact(keep, surfels.center, surfels.axis_u, surfels.axis_v, surfels.color, surfels.body,
               anchor, anchor_u, anchor_v, row, implicit_left, phi_ref, weight_ref, anchor_state,
               checked_min, checked_max, stretch_min, stretch_max, touched, blended);
}

void MultiSurface::Track::follow(const std::vector<std::int32_t>& origin) {
  std::vector<std::uint8_t> keep(anchor.size(), 0);
  for (std::size_t s = 0; s < origin.size() && origin[s] >= 0; ++s) {
    PBA_CHECK(static_cast<std::size_t>(origin[s]) >= s);
    keep[origin[s]] = 1;
  }
  pba::compact(keep, anchor, anchor_u, anchor_v, row, phi_ref, weight_ref, anchor_state,
               checked_min, checked_max);
  const std::size_t n = surfels.size();
  anchor.resize(n), anchor_u.resize(n), anchor_v.resize(n);
  row.resize(n);
  phi_ref.resize(n), weight_ref.resize(n);
  anchor_state.resize(n);
  checked_min.resize(n), checked_max.resize(n);
}

// === Construction

MultiSurface::MultiSurface(const Phyxels& p, const std::vector<std::size_t>& body_begin,
                           const Surfels& rest, const std::vector<std::uint8_t>& selected,
                           MultiSurfaceSettings settings)
    : settings_(settings), field_({}, {}) {
  const std::size_t bodies = body_begin.size() - 1;
  select_members(p, body_begin, selected);
  Surfels& surfels = track_.surfels;
  for (std::size_t s = 0; s < rest.size(); ++s) {
    if (rest.body[s] >= selected.size() || !selected[rest.body[s]]) continue;
    surfels.center.push_back(rest.center[s]);
    surfels.axis_u.push_back(rest.axis_u[s]);
    surfels.axis_v.push_back(rest.axis_v[s]);
    surfels.color.push_back(rest.color[s]);
    surfels.body.push_back(rest.body[s]);
  }
  std::vector<Vec3> now(members_.size());
  for (std::size_t l = 0; l < members_.size(); ++l) {
    now[l] = p.position[members_[l]];
    support_max_ = std::max(support_max_, p.support[members_[l]]);
  }
  field_.update(now);

  // Per body: target spacing, mean colour, inside levels, and the surface radius that puts
  // phi = 0 through the rest surfels (median of |x - xbar| over them).
  ctx_.spacing.assign(bodies, 0.0);
  ctx_.mean_color.assign(bodies, Color(0.5f, 0.5f, 0.5f));
  ctx_.inside_weight.assign(bodies, INFINITY);
  ctx_.inside_fill.assign(bodies, INFINITY);
  ctx_.stray_fill.assign(bodies, 0.0);
  ctx_.other_depth = settings_.other_depth;
  std::vector<double> radius_of_body(bodies, 0.0);
  for (std::size_t b = 0; b < bodies; ++b)
    if (b < selected.size() && selected[b]) calibrate_body(p, body_begin, b, &radius_of_body[b]);
  for (double& sp : ctx_.spacing)
    if (sp <= 0) sp = *std::max_element(ctx_.spacing.begin(), ctx_.spacing.end());
  keep_rest_surface();
  // Then the implicit and the displaced surfels meet without a step where the implicit surface
  // takes over part of an object (a step casts shadow bands under grazing light).
  std::vector<double> r(members_.size());
  for (std::size_t l = 0; l < members_.size(); ++l) r[l] = radius_of_body[p.body[members_[l]]];
  field_.calibrate_surface_radius(r, now, surfels.center, surfels.body, kCalibrationSteps);

  shape0_ = own_shapes(now);
  if (field_.several_groups()) joint_shape0_ = neighborhood_shapes(field_.hash(), shape_radius_);
  boundary0_ = boundaryness(shape0_);
  find_seed_exempt(now);
  bind_rest(p);
}

void MultiSurface::select_members(const Phyxels& p, const std::vector<std::size_t>& body_begin,
                                  const std::vector<std::uint8_t>& selected) {
  local_.assign(p.size(), -1);
  std::vector<double> kernel;
  for (std::size_t b = 0; b + 1 < body_begin.size(); ++b) {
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
  std::vector<std::uint16_t> group(members_.size());
  for (std::size_t l = 0; l < members_.size(); ++l)
    group[l] = static_cast<std::uint16_t>(p.body[members_[l]]);
  field_.set_groups(std::move(group));
}

// Target spacing, mean colour and inside levels of body b, and its surface radius (the field
// must have surface radius 0 here, so phi = |x - xbar|).
void MultiSurface::calibrate_body(const Phyxels& p, const std::vector<std::size_t>& body_begin,
                                  std::size_t b, double* surface_radius) {
  const Surfels& surfels = track_.surfels;
  const FieldFilter own = FieldFilter::own(static_cast<int>(b));
  std::vector<Vec3> pts;
  Color sum = Color::Zero();
  for (std::size_t s = 0; s < surfels.size(); ++s)
    if (surfels.body[s] == b) pts.push_back(surfels.center[s]), sum += surfels.color[s];
  if (pts.size() < 2) return;
  ctx_.mean_color[b] = sum / static_cast<float>(pts.size());
  PointIndex index(pts);
  std::vector<double> nn(pts.size()), dist(pts.size()), w_surface(pts.size()),
      f_surface(pts.size());
  for (std::size_t k = 0; k < pts.size(); ++k) {
    nn[k] = index.nearest_distances(pts[k], 1, k).front();
    const FieldSample f = field_.evaluate(pts[k], own);
    dist[k] = f.defined ? f.value : 0.0;
    w_surface[k] = f.weight;
    f_surface[k] = f.fill;
  }
  ctx_.spacing[b] = median(nn);
  *surface_radius = median(dist);
  // Interior kernel sum: the upper decile over the body's phyxels (the deep ones).
  std::vector<double> w_inside, f_inside;
  for (std::size_t j = body_begin[b]; j < body_begin[b + 1]; ++j) {
    const FieldSample f = field_.evaluate(p.position[j], own);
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

void MultiSurface::keep_rest_surface() {
  rest_ = track_.surfels;
  rest_normal_.resize(rest_.size());
  for (std::size_t s = 0; s < rest_.size(); ++s) rest_normal_[s] = surfel_normal(rest_, s);
  if (!ctx_.spacing.empty())
    rest_hash_.build(
        rest_.center,
        std::max(settings_.rest_reach * *std::max_element(ctx_.spacing.begin(), ctx_.spacing.end()),
                 1e-9));
}

// Boundary phyxels whose seed the rest surfels do not cover (phi = 0 of the coarse cloud lies
// off the rest surface there: a neck, an ear): never seeded while unchanged.
void MultiSurface::find_seed_exempt(const std::vector<Vec3>& now) {
  seed_exempt_.assign(members_.size(), 0);
  const PointHash rest_surfels(track_.surfels.center, std::max(support_max_, 1e-9));
  for (std::size_t l = 0; l < members_.size(); ++l) {
    if (boundary0_[l] < 0.5 || shape0_[l].outward.squaredNorm() == 0) continue;
    const double rk = field_.kernel_radius()[l];
    seed_exempt_[l] = !rest_surfels.any_within(now[l] + 0.25 * rk * shape0_[l].outward, 0.5 * rk);
  }
}

// Rest anchors: the rest surfels themselves, weights as in SurfelDeformer.
void MultiSurface::bind_rest(const Phyxels& p) {
  Track& t = track_;
  const std::size_t n = t.size();
  t.resize(n);
  t.anchor = t.surfels.center;
  t.anchor_u = t.surfels.axis_u;
  t.anchor_v = t.surfels.axis_v;
  t.anchor_state.assign(n, kOnRest);
  t.checked_min.assign(n, 1.0);
  t.checked_max.assign(n, 1.0);
  std::vector<Vec3> rest_pos(members_.size());
  for (std::size_t l = 0; l < members_.size(); ++l) rest_pos[l] = p.rest[members_[l]];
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

// === Binding

bool MultiSurface::adopt_body(const Phyxels& p, std::size_t s, const PointHash& hash) {
  // A surfel made on the implicit surface where bodies touch may lie on the other body: it
  // belongs to the body of its strongest phyxel (or it would be carried off with the wrong
  // one when they part, a stray splat in the air).
  // Only to a body it fuses with: a solid body's surfels stay on it.
  Surfels& surfels = track_.surfels;
  double best = 0;
  std::uint16_t body = surfels.body[s];
  const FieldFilter own = FieldFilter::own(body);
  hash.for_each_within(surfels.center[s], support_max_, [&](std::uint32_t l, double d2) {
    if (!field_.includes(l, own)) return;
    const std::uint32_t j = members_[l];
    const double w = poly6_kernel(d2, p.support[j]);
    if (w > best || (w == best && w > 0 && p.body[j] < body))
      best = w, body = static_cast<std::uint16_t>(p.body[j]);
  });
  if (best <= 0) return false;
  if (body != surfels.body[s]) surfels.body[s] = body, surfels.color[s] = ctx_.mean_color[body];
  return true;
}

// Its place now is where it is bound (the reference of the distance and inside cues).
void MultiSurface::set_reference(std::size_t s) {
  Track& t = track_;
  const FieldSample here =
      field_.evaluate(t.surfels.center[s], FieldFilter::own(t.surfels.body[s]));
  t.phi_ref[s] = here.defined ? here.value : 0.0;
  t.weight_ref[s] = here.fill;
}

void MultiSurface::bind(const Phyxels& p, std::span<const Vec3> rest_pos, std::size_t s,
                        const PointHash& hash, bool rest, const std::vector<Mat3>* f) {
  Track& t = track_;
  const Vec3 x = t.surfels.center[s];
  if (!rest) {
    t.anchor_state[s] = kOffRest;
    if (!adopt_body(p, s, hash)) {  // beyond every support: removed at the next update
      t.row[s].count = 0;
      t.anchor[s] = x, t.anchor_u[s] = t.surfels.axis_u[s], t.anchor_v[s] = t.surfels.axis_v[s];
      return;
    }
  }
  // Poly6 of the phyxel's support, the strongest of the surfel's own body.
  const std::uint16_t body = t.surfels.body[s];
  std::vector<std::pair<std::uint32_t, double>> row;
  hash.for_each_within(x, support_max_, [&](std::uint32_t l, double d2) {
    const std::uint32_t j = members_[l];
    if (p.body[j] != body) return;
    const double w = poly6_kernel(d2, p.support[j]);
    if (w > 0) row.emplace_back(j, w);
  });
  t.row[s] = make_binding_row(row, [&] {  // beyond every support: the nearest phyxel
    double best = INFINITY;
    std::uint32_t bj = 0;
    for (std::size_t l = 0; l < members_.size(); ++l) {
      const std::uint32_t j = members_[l];
      if (p.body[j] != body) continue;
      const double d = (hash.point(l) - x).squaredNorm();
      if (d < best) best = d, bj = j;
    }
    return bj;
  });
  set_reference(s);
  if (rest) return;
  bound_anchor(t.row[s], p, rest_pos, *f, x, t.surfels.axis_u[s], t.surfels.axis_v[s], &t.anchor[s],
               &t.anchor_u[s], &t.anchor_v[s]);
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
      const double w = poly6_falloff(1 - d2 / r2);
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
  Track& t = track_;
  Vec3 u;
  Mat3 fs;
  bound_displacement(t.row[s], p, rest, gradients, t.anchor[s], &u, &fs);
  t.surfels.center[s] = t.anchor[s] + u;
  t.surfels.axis_u[s] = fs * t.anchor_u[s];
  t.surfels.axis_v[s] = fs * t.anchor_v[s];
  std::tie(t.stretch_min[s], t.stretch_max[s]) =
      tangent_stretch(t.anchor_u[s], t.anchor_v[s], t.surfels.axis_u[s], t.surfels.axis_v[s]);
}

// === The update, phase by phase

void MultiSurface::update(const Phyxels& p, std::span<const Vec3> rest,
                          const std::vector<Mat3>& gradients) {
  PBA_CHECK_EQ(gradients.size(), p.size());
  PBA_CHECK_EQ(rest.size(), p.size());
  stats_ = {};
  auto t = Clock::now();
  displace_all(p, rest, gradients);
  stats_.displacement_s = since(t);

  t = Clock::now();
  const Measure m = measure(p);
  Marks marks = classify(p, rest, gradients, m);
  drop_hidden(marks);
  remove_dropped(marks);
  stats_.projection_s = since(t);

  t = Clock::now();
  std::vector<std::int32_t> origin(track_.size());
  for (std::size_t s = 0; s < origin.size(); ++s) origin[s] = static_cast<std::int32_t>(s);
  resample(p, m, origin);
  stats_.resampling_s = since(t);

  t = Clock::now();
  reanchor(p, rest, gradients, origin);
  stats_.displacement_s += since(t);
}

// Displacement from the anchors: u_s = sum_j w_sj (u_j + (F_j - I)(m_s - X_j)), axes mapped by
// F_s = sum_j w_sj F_j (surfel_binding.h).
void MultiSurface::displace_all(const Phyxels& p, std::span<const Vec3> rest,
                                const std::vector<Mat3>& gradients) {
  const std::size_t n = track_.size();
  track_.stretch_min.resize(n);
  track_.stretch_max.resize(n);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t s = 0; s < static_cast<std::ptrdiff_t>(n); ++s)
    displace(p, rest, gradients, s);
}

// The implicit surface of the current phyxels and the topological change at each of them.
MultiSurface::Measure MultiSurface::measure(const Phyxels& p) {
  const std::size_t m = members_.size();
  Measure out;
  out.now.resize(m);
  for (std::size_t l = 0; l < m; ++l) out.now[l] = p.position[members_[l]];
  // Molten phyxels fuse with other bodies: their field and neighbourhood span every body.
  std::vector<std::uint8_t> fusing(m, 0);
  if (!p.liquid_fraction.empty())
    for (std::size_t l = 0; l < m; ++l) fusing[l] = p.liquid_fraction[members_[l]] > 0;
  const bool any_fusing = std::any_of(fusing.begin(), fusing.end(), [](auto f) { return f; });
  field_.set_fusing(fusing);
  field_.update(out.now);
  out.shapes = own_shapes(out.now);
  out.change.resize(m);
  for (std::size_t l = 0; l < m; ++l) out.change[l] = shape_change(out.shapes[l], shape0_[l]);
  out.near_other.assign(m, 0);
  if (field_.several_groups()) {
    if (any_fusing) {
      const std::vector<NeighborhoodShape> joint =
          neighborhood_shapes(field_.hash(), shape_radius_);
      for (std::size_t l = 0; l < m; ++l)
        if (fusing[l])
          out.shapes[l] = joint[l], out.change[l] = shape_change(joint[l], joint_shape0_[l]);
    }
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t l = 0; l < static_cast<std::ptrdiff_t>(m); ++l) {
      const std::uint32_t body = p.body[members_[l]];
      field_.hash().for_each_within(
          out.now[l], field_.kernel_radius()[l], [&](std::uint32_t k, double) {
            out.near_other[l] = out.near_other[l] || p.body[members_[k]] != body;
          });
    }
  }
  out.boundary = boundaryness(out.shapes);
  return out;
}

MultiSurface::Cues MultiSurface::cues(const Phyxels& p, std::size_t s, const Measure& m) const {
  Cues c;
  const BindingRow& row = track_.row[s];
  for (int k = 0; k < row.count; ++k) {
    const std::uint32_t j = row.phyxel[k];
    const double w = row.weight[k];
    c.contact = c.contact || m.near_other[local_[j]];
    c.change += w * m.change[local_[j]];
    c.change_max = std::max(c.change_max, m.change[local_[j]]);
    if (!p.liquid_fraction.empty()) c.liquid += w * p.liquid_fraction[j];
  }
  return c;
}

// Per surfel: back to the rest surface, checked for crowding, blended with the implicit
// surface, or marked for removal.
MultiSurface::Marks MultiSurface::classify(const Phyxels& p, std::span<const Vec3> rest,
                                           const std::vector<Mat3>& gradients, const Measure& m) {
  Track& t = track_;
  const std::size_t n = t.size();
  Marks marks;
  marks.drop.assign(n, 0);
  marks.projected.assign(n, 0);
  marks.warm.assign(n, 0);
  t.touched.assign(n, 0);
  t.blended.assign(n, 0);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::ptrdiff_t s = 0; s < static_cast<std::ptrdiff_t>(n); ++s) {
    const Cues c = cues(p, s, m);
    marks.warm[s] = c.liquid > 0;
    if (t.row[s].count == 0) {  // bound to no phyxel: off the material
      marks.drop[s] = 1;
      continue;
    }
    // Back at rest after a re-anchoring (a contact over): the anchor returns to the rest
    // surface.
    if (t.anchor_state[s] == kOffRest && t.implicit_left[s] == 0 && c.liquid == 0 &&
        c.change < settings_.change_low)
      return_to_rest(p, rest, gradients, s);
    const double step2 = kStretchStep * kStretchStep;
    const bool stretched =
        t.stretch_max[s] > step2 * t.checked_max[s] || t.stretch_min[s] * step2 < t.checked_min[s];
    if (stretched) t.touched[s] = kChanged;
    // Far from any change (no phyxel of the surfel changed its neighbourhood, nothing melted,
    // not on the implicit surface lately) the displaced surfel is kept as it is.
    if (c.change_max < kQuietChange && c.liquid < 0.5 * settings_.liquid_low &&
        t.implicit_left[s] == 0 && !c.contact)
      continue;
    blend(s, c, marks);
  }
  return marks;
}

// A few frames at `rest_rate`, the last step whole; a surfel with no rest counterpart (a tear,
// a lasting merge) stays where it is.
void MultiSurface::return_to_rest(const Phyxels& p, std::span<const Vec3> rest,
                                  const std::vector<Mat3>& gradients, std::size_t s) {
  Track& t = track_;
  const std::uint16_t body = t.surfels.body[s];
  const double sp = ctx_.spacing[body], reach = settings_.rest_reach * sp;
  Vec3 x, nr;
  if (!project_to_rest(t.anchor[s], body, reach, &x, &nr) || (x - t.anchor[s]).norm() > reach) {
    t.anchor_state[s] = kNoRest;
    return;
  }
  const Vec3 d = x - t.anchor[s];
  const bool done = d.norm() <= 0.25 * sp;
  const double step = done ? 1.0 : settings_.rest_rate;
  const Vec3 na = t.anchor_u[s].cross(t.anchor_v[s]);
  const double r = std::sqrt(t.anchor_u[s].norm() * t.anchor_v[s].norm());
  Vec3 nb = na.squaredNorm() > 0 ? Vec3((1 - step) * na.normalized() + step * nr) : nr;
  if (nb.squaredNorm() < 1e-12) nb = nr;
  t.anchor[s] += step * d;
  tangent_axes(nb.normalized(), r, &t.anchor_u[s], &t.anchor_v[s]);
  if (done) t.anchor_state[s] = kOnRest;
  displace(p, rest, gradients, s);
  set_reference(s);
  t.touched[s] = kChanged;  // checked for crowding against its neighbours
}

void MultiSurface::blend(std::size_t s, const Cues& c, Marks& marks) {
  Track& t = track_;
  Surfels& surfels = t.surfels;
  const std::uint16_t body = surfels.body[s];
  const Vec3 xd = surfels.center[s];
  const FieldFilter own = FieldFilter::own(body);
  const FieldSample f = field_.evaluate(xd, own);
  const double h = field_.max_kernel_radius();
  const double moved = std::abs(f.value - t.phi_ref[s]);
  // A displaced splat of partly molten material turned against the outside (a slumped
  // region carries rest normals): the displacement field is broken there. (Not on solid
  // parts: on a thin ear x - xbar is no guide to the outside.)
  const double facing = f.defined ? surfel_normal(surfels, s).dot(f.outward) : 1.0;
  const double measured = std::max(
      {smoothstep(settings_.change_low, settings_.change_high, c.change),
       smoothstep(settings_.liquid_low, settings_.liquid_high, c.liquid),
       f.defined ? smoothstep(settings_.distance_low * h, settings_.distance_high * h, moved) : 1.0,
       c.liquid > 0 && facing < settings_.facing_low ? 1.0 : 0.0});
  t.blended[s] = measured >= 0.5;  // clearly changed: stays implicit for a while
  const double a = t.implicit_left[s] > 0 ? 1.0 : measured;
  // Left inside merged material, or beyond the reach of every phyxel: the fill step restores
  // the surface where it is missing. (A surfel of a concave rest region, a neck, starts above
  // the inside level: it counts as inside only once its kernel sum has grown well beyond its
  // own.) Inside another body: its own phyxels' field, not the surfel's (two bodies that touch
  // meet at their surfaces, where the fill of either is half its interior value).
  const bool in_other = c.contact && f.foreign &&
                        ctx_.inside_other(field_.evaluate(xd, FieldFilter::other_than(body)), body);
  if (!f.defined || in_other ||
      (ctx_.inside(f, body) && f.fill > kInsideGrowth * t.weight_ref[s])) {
    marks.drop[s] = 1;
    return;
  }
  if (a <= 0) return;
  Vec3 xp = xd;
  FieldSample at;
  if (!field_.project(xp, &at, own) || ctx_.off_surface(at, body)) {
    marks.drop[s] = a > 0.2;  // torn off the surface: the fill step replaces it
    return;
  }
  // A partial blend (the edge of a changed region) is made from the displaced position every
  // frame, not accumulated through re-anchoring (repeated, any weight converges to the
  // implicit surface and the blend zone shrinks to a step): the surfel keeps its anchor.
  t.touched[s] = a < 1 ? kChanged : kMoved;
  marks.projected[s] = a >= 0.5 ? 2 : 1;
  surfels.center[s] = (1 - a) * xd + a * xp;
  const Vec3 nd = surfel_normal(surfels, s), np = at.outward;
  const Vec3 nb = ((1 - a) * nd + a * np).normalized();
  const double r = std::min(std::sqrt(surfels.axis_u[s].norm() * surfels.axis_v[s].norm()),
                            settings_.resample.max_radius * ctx_.spacing[body]);
  tangent_axes(nb, r, &surfels.axis_u[s], &surfels.axis_v[s]);
}

// A displaced surfel of partly molten material just behind the implicit surface where that
// took over (the edge of the molten skirt) is hidden, but where the implicit splats leave it
// visible it lies in their shadow: dark speckled patches (the band along the wax bunny's
// waist, the dimple on its tail). It is removed; the implicit surfels in front cover it.
// (Not on solid material, nor partial blends: on elastic blobs in contact that left a fin of
// splats in the gap for a frame when they parted.)
void MultiSurface::drop_hidden(Marks& marks) {
  const Surfels& surfels = track_.surfels;
  const std::size_t n = surfels.size();
  std::vector<Vec3> cover;
  std::vector<std::uint32_t> cover_of;
  for (std::size_t s = 0; s < n; ++s)
    if (marks.projected[s] == 2 && !marks.drop[s])
      cover.push_back(surfels.center[s]), cover_of.push_back(static_cast<std::uint32_t>(s));
  if (cover.empty()) return;
  const double reach = kHiddenReach * *std::max_element(ctx_.spacing.begin(), ctx_.spacing.end());
  const PointHash cover_hash(cover, reach);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::ptrdiff_t s = 0; s < static_cast<std::ptrdiff_t>(n); ++s) {
    if (marks.projected[s] || marks.drop[s] || !marks.warm[s] || track_.row[s].count == 0) continue;
    const double sp = ctx_.spacing[surfels.body[s]];
    const Vec3 x = surfels.center[s], nd = surfel_normal(surfels, s);
    bool hidden = false;
    cover_hash.for_each_within(x, kHiddenReach * sp, [&](std::uint32_t c, double) {
      const std::uint32_t o = cover_of[c];
      const Vec3 no = surfel_normal(surfels, o);
      hidden = hidden || (no.dot(nd) > 0 && (x - cover[c]).dot(no) < -kHiddenDepth * sp);
    });
    if (hidden) marks.drop[s] = 2;
  }
}

void MultiSurface::remove_dropped(const Marks& marks) {
  const std::size_t n = track_.size();
  std::vector<std::uint8_t> keep(n);
  for (std::size_t s = 0; s < n; ++s) {
    stats_.removed_inside += marks.drop[s] == 1;
    stats_.removed_hidden += marks.drop[s] == 2;
    stats_.blended += marks.projected[s] != 0;
    keep[s] = !marks.drop[s];
  }
  track_.compact(keep);
}

// Resampling, seeded at boundary phyxels that may lack surface.
void MultiSurface::resample(const Phyxels& p, const Measure& m, std::vector<std::int32_t>& origin) {
  std::vector<SurfaceSeed> seeds;
  for (std::size_t l = 0; l < members_.size(); ++l) {
    if (m.boundary[l] < 0.5 || m.shapes[l].outward.squaredNorm() == 0) continue;
    const std::uint32_t j = members_[l];
    // Only where surface is new: a phyxel that became boundary (a tear, a split) or melted.
    // At the rest boundary the displaced surfels are the surface, even where phi = 0 of the
    // coarse cloud lies off it.
    const bool melted = !p.liquid_fraction.empty() && p.liquid_fraction[j] > settings_.liquid_low;
    if (seed_exempt_[l] && m.change[l] < settings_.change_low && !melted) continue;
    const double r = field_.kernel_radius()[l];
    seeds.push_back({m.now[l] + 0.25 * r * m.shapes[l].outward, 0.5 * r,
                     static_cast<std::uint16_t>(p.body[j])});
  }
  stats_.resample = resample_surfels(track_.surfels, track_.touched, origin, field_, ctx_, seeds,
                                     settings_.resample);
}

// Carry the anchors of untouched surfels; re-anchor moved and new ones. Kept surfels keep their
// order (origin[s] >= s, increasing), new ones are at the end.
void MultiSurface::reanchor(const Phyxels& p, std::span<const Vec3> rest,
                            const std::vector<Mat3>& gradients,
                            const std::vector<std::int32_t>& origin) {
  Track& t = track_;
  const std::size_t out = t.size();
  left_scratch_.resize(out);
  for (std::size_t s = 0; s < out; ++s) {
    if (origin[s] < 0) {  // new: stays implicit if seeded or split from an implicit surfel
      const std::int32_t parent = -2 - origin[s];
      const bool implicit = parent < 0 || t.blended[parent] || t.implicit_left[parent] > 0;
      left_scratch_[s] = implicit ? static_cast<std::uint8_t>(settings_.implicit_frames) : 0;
    } else {
      const std::size_t o = static_cast<std::size_t>(origin[s]);
      left_scratch_[s] = t.blended[o]
                             ? static_cast<std::uint8_t>(settings_.implicit_frames)
                             : static_cast<std::uint8_t>(std::max(0, t.implicit_left[o] - 1));
    }
  }
  std::swap(t.implicit_left, left_scratch_);
  for (std::size_t s = 0; s < out && origin[s] >= 0; ++s)
    if (t.touched[s] == kChanged) {  // checked now: the next check waits for more stretch
      t.checked_min[origin[s]] = t.stretch_min[origin[s]];
      t.checked_max[origin[s]] = t.stretch_max[origin[s]];
    }
  t.follow(origin);
#pragma omp parallel for schedule(dynamic, 64)
  for (std::ptrdiff_t s = 0; s < static_cast<std::ptrdiff_t>(out); ++s) {
    if (t.touched[s] != kMoved && origin[s] >= 0) continue;
    bind(p, rest, s, field_.hash(), false, &gradients);
    // Its stretch as bound: the gradient it is anchored with maps the anchor axes onto its own.
    Mat3 fs = Mat3::Zero();
    for (int r = 0; r < t.row[s].count; ++r)
      fs += t.row[s].weight[r] * gradients[t.row[s].phyxel[r]];
    std::tie(t.checked_min[s], t.checked_max[s]) =
        tangent_stretch(t.anchor_u[s], t.anchor_v[s], fs * t.anchor_u[s], fs * t.anchor_v[s]);
  }
}

}  // namespace pba
