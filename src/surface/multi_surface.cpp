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
    for (std::size_t j = body_begin[b]; j < body_begin[b + 1]; ++j) {
      local_[j] = static_cast<std::int32_t>(members_.size());
      members_.push_back(static_cast<std::uint32_t>(j));
      kernel.push_back(settings_.kernel_factor * p.mean_spacing[j]);
    }
  }
  for (std::uint32_t j : members_)
    shape_radius_.push_back(settings_.measure_factor * p.mean_spacing[j]);
  field_ = ImplicitSurface(kernel, std::vector<double>(members_.size(), 0.0));

  for (std::size_t s = 0; s < rest.size(); ++s) {
    if (rest.body[s] >= selected.size() || !selected[rest.body[s]]) continue;
    surfels_.center.push_back(rest.center[s]);
    surfels_.axis_u.push_back(rest.axis_u[s]);
    surfels_.axis_v.push_back(rest.axis_v[s]);
    surfels_.color.push_back(rest.color[s]);
    surfels_.body.push_back(rest.body[s]);
  }

  prev_position_.resize(members_.size());
  for (std::size_t l = 0; l < members_.size(); ++l) prev_position_[l] = p.position[members_[l]];
  prev_inverse_.assign(members_.size(), Mat3::Identity());
  field_.update(prev_position_);

  // Per body: target spacing, mean colour, and the surface radius that puts phi = 0 through
  // the rest surfels (median of |x - xbar| over them).
  ctx_.spacing.assign(bodies, 0.0);
  ctx_.mean_color.assign(bodies, Color(0.5f, 0.5f, 0.5f));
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
    std::vector<double> nn(pts.size()), dist(pts.size());
    for (std::size_t k = 0; k < pts.size(); ++k) {
      nn[k] = index.nearest_distances(pts[k], 1, k).front();
      const FieldSample f = field_.evaluate(pts[k]);  // radius 0: value = |x - xbar|
      dist[k] = f.defined ? f.value : 0.0;
    }
    ctx_.spacing[b] = median(nn);
    radius_of_body[b] = median(dist);
  }
  for (double& sp : ctx_.spacing)
    if (sp <= 0) sp = *std::max_element(ctx_.spacing.begin(), ctx_.spacing.end());
  std::vector<double> r(members_.size());
  for (std::size_t l = 0; l < members_.size(); ++l) r[l] = radius_of_body[p.body[members_[l]]];
  field_.set_surface_radius(r);

  shape0_ = neighborhood_shapes(field_.hash(), shape_radius_);
  bind(p);
}

std::vector<double> MultiSurface::boundaryness(const std::vector<NeighborhoodShape>& shapes) const {
  std::vector<double> b(shapes.size());
  for (std::size_t l = 0; l < shapes.size(); ++l)
    b[l] = pba::boundaryness(shapes[l].isotropy, settings_.interior_isotropy,
                             settings_.boundary_isotropy);
  return b;
}

void MultiSurface::bind(const Phyxels& p) {
  // Same weights as SurfelDeformer (poly6 of the phyxel's support, the strongest
  // `neighbors` of the surfel's own body), measured at the current positions.
  const std::size_t n = surfels_.size();
  double hmax = 0;
  for (std::uint32_t j : members_) hmax = std::max(hmax, p.support[j]);
  const PointHash& hash = field_.hash();  // current member positions
  std::vector<std::vector<std::pair<std::uint32_t, double>>> rows(n);
  const int keep = settings_.neighbors;
#pragma omp parallel for schedule(dynamic, 256)
  for (std::ptrdiff_t s = 0; s < static_cast<std::ptrdiff_t>(n); ++s) {
    auto& row = rows[s];
    const Vec3& x = surfels_.center[s];
    hash.for_each_within(x, hmax, [&](std::uint32_t l, double d2) {
      const std::uint32_t j = members_[l];
      if (p.body[j] != surfels_.body[s]) return;
      const double w = poly6_kernel(d2, p.support[j]);
      if (w > 0) row.emplace_back(l, w);
    });
    if (static_cast<int>(row.size()) > keep) {
      std::nth_element(row.begin(), row.begin() + keep, row.end(), [](auto& a, auto& c) {
        return a.second > c.second || (a.second == c.second && a.first < c.first);
      });
      row.resize(keep);
    }
    if (row.empty()) {  // beyond every support: follow the nearest phyxel of the body
      double best = INFINITY;
      std::uint32_t bl = 0;
      for (std::size_t l = 0; l < members_.size(); ++l) {
        if (p.body[members_[l]] != surfels_.body[s]) continue;
        const double d = (hash.point(l) - x).squaredNorm();
        if (d < best) best = d, bl = static_cast<std::uint32_t>(l);
      }
      if (best < INFINITY) row.emplace_back(bl, 1.0);
    }
    std::sort(row.begin(), row.end());
  }
  offset_.assign(n + 1, 0);
  for (std::size_t s = 0; s < n; ++s) offset_[s + 1] = offset_[s] + rows[s].size();
  phyxel_.resize(offset_[n]);
  weight_.resize(offset_[n]);
  for (std::size_t s = 0; s < n; ++s) {
    double sum = 0;
    for (const auto& [l, w] : rows[s]) sum += w;
    for (std::size_t k = 0; k < rows[s].size(); ++k) {
      phyxel_[offset_[s] + k] = rows[s][k].first;
      weight_[offset_[s] + k] = rows[s][k].second / sum;
    }
  }
}

void MultiSurface::update(const Phyxels& p, const std::vector<Mat3>& gradients) {
  PBA_CHECK_EQ(gradients.size(), p.size());
  stats_ = {};
  const std::size_t m = members_.size();

  // 1. Displacement from the last update to now: u_s = sum_j w_sj (du_j + (G_j - I)(x_s - x_j))
  //    with G_j = F_j F_j,prev^-1 the deformation since then.
  auto t = Clock::now();
  std::vector<Vec3> now(m);
  std::vector<Mat3> step_gradient(m), inverse(m);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t l = 0; l < static_cast<std::ptrdiff_t>(m); ++l) {
    const std::uint32_t j = members_[l];
    now[l] = p.position[j];
    const Mat3& f = gradients[j];
    const double det = f.determinant();
    inverse[l] = std::abs(det) > 1e-8 ? Mat3(f.inverse()) : Mat3::Identity();
    step_gradient[l] = f * prev_inverse_[l];
  }
  const std::size_t n = surfels_.size();
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t s = 0; s < static_cast<std::ptrdiff_t>(n); ++s) {
    Vec3 u = Vec3::Zero();
    Mat3 g = Mat3::Zero();
    const Vec3 x = surfels_.center[s];
    for (std::uint32_t k = offset_[s]; k < offset_[s + 1]; ++k) {
      const std::uint32_t l = phyxel_[k];
      u += weight_[k] * (now[l] - prev_position_[l] +
                         (step_gradient[l] - Mat3::Identity()) * (x - prev_position_[l]));
      g += weight_[k] * step_gradient[l];
    }
    surfels_.center[s] = x + u;
    surfels_.axis_u[s] = g * surfels_.axis_u[s];
    surfels_.axis_v[s] = g * surfels_.axis_v[s];
  }
  stats_.displacement_s = since(t);

  // 2. Implicit surface and topological change at the phyxels; projection and blend.
  t = Clock::now();
  field_.update(now);
  const std::vector<NeighborhoodShape> shapes = neighborhood_shapes(field_.hash(), shape_radius_);
  const std::vector<double> boundary = boundaryness(shapes);
  std::vector<double> change(m);
  for (std::size_t l = 0; l < m; ++l) change[l] = shape_change(shapes[l], shape0_[l]);
  std::vector<std::uint8_t> drop(n, 0), touched(n, 0);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::ptrdiff_t s = 0; s < static_cast<std::ptrdiff_t>(n); ++s) {
    double tau = 0;
    for (std::uint32_t k = offset_[s]; k < offset_[s + 1]; ++k)
      tau += weight_[k] * change[phyxel_[k]];
    const Vec3 xd = surfels_.center[s];
    const FieldSample f = field_.evaluate(xd);
    const double h = field_.max_kernel_radius();
    const double a = std::max(
        smoothstep(settings_.change_low, settings_.change_high, tau),
        smoothstep(settings_.distance_low * h, settings_.distance_high * h, std::abs(f.value)));
    // Left inside merged material, or beyond the reach of every phyxel: the fill step
    // restores the surface where it is missing.
    if (!f.defined || f.depth < settings_.inside_depth) {
      drop[s] = 1;
      continue;
    }
    if (a <= 0) continue;
    Vec3 xp = xd;
    FieldSample at;
    if (!field_.project(xp, &at)) {
      drop[s] = a > 0.2;  // torn off the surface: the fill step replaces it
      continue;
    }
    touched[s] = 1;
    surfels_.center[s] = (1 - a) * xd + a * xp;
    const Vec3 nd = surfel_normal(surfels_, s), np = at.gradient.normalized();
    const Vec3 nb = ((1 - a) * nd + a * np).normalized();
    const double r = std::sqrt(surfels_.axis_u[s].norm() * surfels_.axis_v[s].norm());
    tangent_axes(nb, r, &surfels_.axis_u[s], &surfels_.axis_v[s]);
  }
  std::size_t k = 0;
  for (std::size_t s = 0; s < n; ++s) {
    stats_.removed_inside += drop[s];
    stats_.blended += touched[s];
    if (drop[s]) continue;
    surfels_.center[k] = surfels_.center[s];
    surfels_.axis_u[k] = surfels_.axis_u[s];
    surfels_.axis_v[k] = surfels_.axis_v[s];
    surfels_.color[k] = surfels_.color[s];
    surfels_.body[k] = surfels_.body[s];
    touched[k] = touched[s];
    ++k;
  }
  for (auto* v : {&surfels_.center, &surfels_.axis_u, &surfels_.axis_v}) v->resize(k);
  surfels_.color.resize(k);
  surfels_.body.resize(k);
  touched.resize(k);
  stats_.projection_s = since(t);

  // 3. Resampling, seeded at boundary phyxels that may lack surface.
  t = Clock::now();
  std::vector<SurfaceSeed> seeds;
  for (std::size_t l = 0; l < m; ++l) {
    if (boundary[l] < 0.5 || shapes[l].outward.squaredNorm() == 0) continue;
    const std::uint32_t j = members_[l];
    const double r = settings_.kernel_factor * p.mean_spacing[j];
    seeds.push_back(
        {now[l] + 0.25 * r * shapes[l].outward, 0.5 * r, static_cast<std::uint16_t>(p.body[j])});
  }
  stats_.resample = resample_surfels(surfels_, touched, field_, ctx_, seeds, settings_.resample);
  stats_.resampling_s = since(t);

  // Bind the (new) surfels to the phyxels for the next update.
  t = Clock::now();
  prev_position_ = std::move(now);
  prev_inverse_ = std::move(inverse);
  bind(p);
  stats_.displacement_s += since(t);
}

}  // namespace pba
