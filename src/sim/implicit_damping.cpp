#include "sim/implicit_damping.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "sim/capacity.h"
#include "sim/deterministic_sum.h"

namespace pba {

namespace {
using Index = std::ptrdiff_t;
// Removes the component along a contact normal (none where `contact` is empty or zero).
void filter(std::span<const Vec3> contact, std::size_t i, Vec3& x) {
  if (!contact.empty()) x -= x.dot(contact[i]) * contact[i];
}

// Mass-weighted sums of one body over a range of phyxels, for removing a velocity field's
// rigid part.
struct RigidSums {
  double m = 0;
  Vec3 mx = Vec3::Zero(), mv = Vec3::Zero(), mxv = Vec3::Zero();
  Mat3 mxx = Mat3::Zero();
  RigidSums& operator+=(const RigidSums& o) {
    m += o.m, mx += o.mx, mv += o.mv, mxv += o.mxv, mxx += o.mxx;
    return *this;
  }
};
}  // namespace

ImplicitDamping::ImplicitDamping(const Phyxels& p, double tolerance, int max_iterations,
                                 bool warm_start, bool extrapolate)
    : tolerance_(tolerance),
      total_mass_(deterministic_sum<double>(p.size(), [&](std::size_t i) { return p.mass[i]; })),
      max_iterations_(max_iterations),
      r_(p.size()),
      d_(p.size()),
      ad_(p.size()),
      delta_(p.size(), Vec3::Zero()),
      warm_start_(warm_start),
      extrapolate_(extrapolate && warm_start) {
  std::size_t bodies = 0;
  for (std::uint16_t b : p.body) bodies = std::max<std::size_t>(bodies, b + 1u);
  body_pinned_.assign(bodies, 0);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.pinned[i]) body_pinned_[p.body[i]] = 1;
}

// out = (M + dt K_v) x, zero at pinned phyxels (their velocity is prescribed); returns x^T out
// (summed in the same sweep).
double ImplicitDamping::apply_operator(InternalForces& forces, const Phyxels& p, double dt,
                                       std::span<const Vec3> x, std::span<Vec3> out) {
  forces.viscous(p, x, out);
  return deterministic_sum<double>(p.size(), [&](std::size_t i) {
    out[i] = p.pinned[i] ? Vec3::Zero() : Vec3(p.mass[i] * x[i] - dt * out[i]);
    return x[i].dot(out[i]);
  });
}

// Removes from delta_ the rigid motion of every body without pins or collider contacts, mass
// weighted about its current centre of mass (afterwards sum m delta = 0 and
// sum m (x - c) x delta = 0). A held body's momentum is not conserved (the pins and the
// colliders push it), so its correction is kept whole.
void ImplicitDamping::remove_rigid_part(const Phyxels& p, std::span<const Vec3> contact) {
  body_held_ = body_pinned_;
  for (std::size_t i = 0; i < contact.size(); ++i)
    if (!contact[i].isZero()) body_held_[p.body[i]] = 1;
  constexpr std::size_t kBlock = 1024;
  const std::size_t n = p.size(), bodies = body_pinned_.size();
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<RigidSums> partial(blocks * bodies);
#pragma omp parallel for schedule(static)
  for (Index b = 0; b < static_cast<Index>(blocks); ++b) {
    const std::size_t end = std::min(n, (b + 1) * kBlock);
    for (std::size_t i = b * kBlock; i < end; ++i) {
      RigidSums& s = partial[b * bodies + p.body[i]];
      const double m = p.mass[i];
      const Vec3& x = p.position[i];
      s.m += m;
      s.mx += m * x;
      s.mv += m * delta_[i];
      s.mxv += m * x.cross(delta_[i]);
      s.mxx.noalias() += (m * x) * x.transpose();
    }
  }
  std::vector<Vec3> lin(bodies, Vec3::Zero()), ang(bodies, Vec3::Zero()), centre(bodies);
  for (std::size_t body = 0; body < bodies; ++body) {
    RigidSums s;
    for (std::size_t b = 0; b < blocks; ++b) s += partial[b * bodies + body];
    if (body_held_[body] || !(s.m > 0)) continue;
    const Vec3 c = s.mx / s.m;
    const Vec3 l = s.mxv - c.cross(s.mv);  // angular momentum of m delta about c
    const Mat3 cov = s.mxx - s.m * c * c.transpose();
    const Mat3 inertia = cov.trace() * Mat3::Identity() - cov;
    // Pseudo-inverse: a flat or thin body has (near) zero inertia about some axis.
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(inertia);
    const double top = eig.eigenvalues().maxCoeff();
    Vec3 inv = Vec3::Zero();
    for (int k = 0; k < 3; ++k)
      if (eig.eigenvalues()[k] > 1e-12 * top) inv[k] = 1.0 / eig.eigenvalues()[k];
    lin[body] = s.mv / s.m;
    ang[body] = eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose() * l;
    centre[body] = c;
  }
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < static_cast<Index>(n); ++i) {
    const std::size_t body = p.body[i];
    if (body_held_[body] || p.pinned[i]) continue;
    const Vec3 rigid = lin[body] + ang[body].cross(p.position[i] - centre[body]);
    delta_[i] -= rigid;
  }
}

// Warm start: the first guess delta_0 is the linear extrapolation 2 delta_n - delta_n-1 of the
// last two solves' corrections (the last one alone after the first solve), its rigid part
// removed so CG's conservation of momentum and angular momentum still holds exactly.
//
// Stopping test: |r|_M^-1 <= tolerance |delta|_M for the current correction delta = v - v*.
// A = M + dt K_v >= M, so the velocity error e = A^-1 r has |e|_M <= |r|_M^-1: the correction
// is within `tolerance` of itself in the kinetic-energy norm. (The test needs no reference
// residual, so the warm start costs no operator application beyond CG's own.)
DampingSolve ImplicitDamping::apply(InternalForces& forces, const Phyxels& p, double dt,
                                    std::span<Vec3> v, std::span<const Vec3> contact) {
  const Index n = static_cast<Index>(p.size());
  const bool warm = warm_start_ && solves_ > 0;
  if (warm) {
    if (extrapolate_) {
      if (solves_ == 1) last_delta_ = delta_;
#pragma omp parallel for schedule(static)
      for (Index i = 0; i < n; ++i) {
        const Vec3 d = delta_[i];
        delta_[i] = 2 * d - last_delta_[i];
        last_delta_[i] = d;
      }
    }
    remove_rigid_part(p, contact);
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
      filter(contact, i, delta_[i]);
      if (!p.pinned[i]) v[i] += delta_[i];
    }
  }
  // rz = r^T M^-1 r and |delta|_M^2, summed in the sweep that updates phyxel i by `update(i)`
  // (the sums are added in a fixed order: the same bits for any thread count).
  const auto sums = [&](auto&& update) {
    return deterministic_sum<Eigen::Vector2d>(
        p.size(),
        [&](std::size_t i) {
          update(i);
          return Eigen::Vector2d(r_[i].dot(r_[i] / p.mass[i]), p.mass[i] * delta_[i].squaredNorm());
        },
        Eigen::Vector2d::Zero());
  };
  // r = b - A v0 = dt f_visc(v0) - M (v0 - v*)
  forces.viscous(p, v, r_);
  Eigen::Vector2d s = sums([&](std::size_t i) {
    if (!warm || p.pinned[i]) delta_[i].setZero();
    r_[i] = p.pinned[i] ? Vec3::Zero() : Vec3(dt * r_[i] - p.mass[i] * delta_[i]);
    filter(contact, i, r_[i]);
    d_[i] = r_[i] / p.mass[i];
  });
  // A floor of 1e-6 m/s, so a body at rest does not chase round-off. CG keeps sum m v and
  // sum x x m v unchanged at every iteration (the residual carries no net force or torque), so
  // stopping early never breaks momentum conservation.
  const double floor = 1e-6 * std::sqrt(total_mass_);
  const auto done = [&](const Eigen::Vector2d& rz_delta) {
    return std::sqrt(std::max(rz_delta[0], 0.0)) <=
           std::max(tolerance_ * std::sqrt(rz_delta[1]), floor);
  };
  DampingSolve out;
  while (!done(s) && out.iterations < max_iterations_) {
    const double dad = apply_operator(forces, p, dt, d_, ad_);
    if (!(dad > 0)) break;
    const double alpha = s[0] / dad;
    const Eigen::Vector2d s_new = sums([&](std::size_t i) {
      v[i] += alpha * d_[i];
      delta_[i] += alpha * d_[i];
      r_[i] -= alpha * ad_[i];
      filter(contact, i, r_[i]);
    });
    const double beta = s_new[0] / s[0];
    s = s_new;
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) d_[i] = r_[i] / p.mass[i] + beta * d_[i];
    ++out.iterations;
  }
  ++solves_;
  return out;
}

std::size_t ImplicitDamping::state_bytes() const {
  return capacity_bytes(r_, d_, ad_, delta_, last_delta_);
}

}  // namespace pba
