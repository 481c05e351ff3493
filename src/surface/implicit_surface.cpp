#include "surface/implicit_surface.h"

#include <algorithm>

#include "sim/kernel.h"

namespace pba {

namespace {
constexpr int kNewtonSteps = 20;
constexpr double kTolerance = 1e-4;  // of the kernel radius
}  // namespace

ImplicitSurface::ImplicitSurface(std::vector<double> kernel_radius,
                                 std::vector<double> surface_radius)
    : kernel_radius_(std::move(kernel_radius)), surface_radius_(std::move(surface_radius)) {
  for (double h : kernel_radius_) h_max_ = std::max(h_max_, h);
}

void ImplicitSurface::set_groups(std::vector<std::uint16_t> group) {
  group_ = std::move(group);
  several_groups_ = std::any_of(group_.begin(), group_.end(),
                                [&](std::uint16_t g) { return g != group_.front(); });
}

void ImplicitSurface::update(std::span<const Vec3> positions) {
  hash_.build(positions, h_max_);
  const std::size_t n = positions.size();
  self_sum_.resize(n);
  self_sum_own_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(n); ++i) {
    double w_sum = 0, w_own = 0;
    const FieldFilter own = FieldFilter::own(several_groups_ ? group_[i] : 0);
    hash_.for_each_within(positions[i], h_max_, [&](std::uint32_t j, double d2) {
      const double h2 = kernel_radius_[j] * kernel_radius_[j];
      if (d2 >= h2) return;
      const double t = 1.0 - d2 / h2;
      w_sum += poly6_falloff(t);
      if (includes(j, own)) w_own += poly6_falloff(t);
    });
    self_sum_[i] = w_sum;
    self_sum_own_[i] = w_own;
  }
}

void ImplicitSurface::calibrate_surface_radius(const std::vector<double>& start,
                                               std::span<const Vec3> positions,
                                               std::span<const Vec3> surface,
                                               std::span<const std::uint16_t> surface_group,
                                               int steps) {
  std::vector<double> r = start;
  set_surface_radius(r);
  if (surface.empty()) return;
  const PointHash near_surface(surface, std::max(h_max_, 1e-9));
  std::vector<double> residual(surface.size());
  for (int it = 0; it < steps; ++it) {
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t s = 0; s < static_cast<std::ptrdiff_t>(surface.size()); ++s) {
      const FieldSample f = evaluate(surface[s], FieldFilter::own(surface_group[s]));
      residual[s] = f.defined ? f.value : 0.0;
    }
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t l = 0; l < static_cast<std::ptrdiff_t>(positions.size()); ++l) {
      const double h = kernel_radius_[l], h2 = h * h;
      double sum = 0, weight = 0;
      near_surface.for_each_within(positions[l], h, [&](std::uint32_t s, double d2) {
        const double w = poly6_falloff(1 - d2 / h2);
        sum += w * residual[s];
        weight += w;
      });
      if (weight > 0) r[l] = std::clamp(r[l] + sum / weight, 0.25 * start[l], 2.0 * start[l]);
    }
    set_surface_radius(r);
  }
}

FieldSample ImplicitSurface::evaluate(const Vec3& x, FieldFilter filter) const {
  const bool everything = filter.body < 0 || !several_groups_;
  const std::vector<double>& self = everything ? self_sum_ : self_sum_own_;
  // xbar = S / W and rbar = R / W; their gradients from dS = sum x_j grad w_j^T, dW, dR.
  double w_sum = 0, r_sum = 0, interior = 0;
  Vec3 s_sum = Vec3::Zero(), dw_sum = Vec3::Zero(), dr_sum = Vec3::Zero();
  Mat3 ds_sum = Mat3::Zero();
  bool foreign = false;
  hash_.for_each_within(x, h_max_, [&](std::uint32_t j, double d2) {
    const double h2 = kernel_radius_[j] * kernel_radius_[j];
    if (d2 >= h2) return;
    if (!includes(j, filter)) {
      foreign = true;
      return;
    }
    const double t = 1.0 - d2 / h2;
    const double w = poly6_falloff(t);
    const Vec3& xj = hash_.point(j);
    const Vec3 dw = (-6.0 * t * t / h2) * (x - xj);
    w_sum += w;
    interior = std::max(interior, self[j]);
    s_sum += w * xj;
    r_sum += w * surface_radius_[j];
    dw_sum += dw;
    ds_sum += xj * dw.transpose();
    dr_sum += surface_radius_[j] * dw;
  });
  FieldSample f;
  f.weight = w_sum;
  f.foreign = foreign;
  if (w_sum <= 1e-12) return f;
  f.fill = w_sum / interior;
  const Vec3 xbar = s_sum / w_sum;
  const double rbar = r_sum / w_sum;
  const Vec3 d = x - xbar;
  const double len = d.norm();
  if (len <= 1e-12 * h_max_) return f;  // on the centroid: no direction
  // d xbar / dx = (dS - xbar dW^T) / W;  d rbar / dx = (dR - rbar dW) / W.
  const Mat3 jac = (ds_sum - xbar * dw_sum.transpose()) / w_sum;
  const Vec3 dr = (dr_sum - rbar * dw_sum) / w_sum;
  f.defined = true;
  f.value = len - rbar;
  f.gradient = (Mat3::Identity() - jac).transpose() * (d / len) - dr;
  f.depth = len / rbar;
  f.outward = d / len;
  return f;
}

bool ImplicitSurface::project(Vec3& x, FieldSample* at, FieldFilter filter) const {
  Vec3 y = x;
  const double max_step = 0.5 * h_max_;
  for (int k = 0; k < kNewtonSteps; ++k) {
    const FieldSample f = evaluate(y, filter);
    if (!f.defined) return false;
    const double g2 = f.gradient.squaredNorm();
    if (std::abs(f.value) < kTolerance * h_max_) {
      if (at) *at = f;
      x = y;
      return true;
    }
    // Newton along the gradient where it points out of the material; where it does not (xbar
    // moving faster than x), a distance step along (x - xbar) instead.
    const bool newton = g2 > 1e-12 && f.gradient.dot(f.outward) > 0.5 * std::sqrt(g2);
    Vec3 step = newton ? Vec3((f.value / g2) * f.gradient) : Vec3(f.value * f.outward);
    const double len = step.norm();
    if (len > max_step) step *= max_step / len;
    y -= step;
  }
  return false;
}

}  // namespace pba
