// Reference for beam vibration tests: the first bending mode of a Timoshenko beam (shear and
// rotary inertia included), by finite elements fine enough (160 linear elements, reduced shear
// integration) that their own error is far below the tolerances compared against.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <vector>

namespace pba::test {

struct BeamMode {
  double omega = 0;       // rad/s
  std::vector<double> w;  // transverse mode shape at the requested x
};

// Square section of side `side`, length `length`; clamped at x = 0 or free-free.
inline BeamMode timoshenko_first_mode(double length, double side, double young, double poisson,
                                      double density, bool clamped,
                                      const std::vector<double>& samples) {
  const int ne = 160, nn = ne + 1;
  const double le = length / ne, area = side * side, inertia = std::pow(side, 4) / 12;
  const double shear = young / (2 * (1 + poisson));
  const double kappa = 10 * (1 + poisson) / (12 + 11 * poisson);  // Cowper, square section
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(2 * nn, 2 * nn), m = k;
  for (int e = 0; e < ne; ++e) {
    const int d[4] = {2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3};  // w0 theta0 w1 theta1
    const Eigen::Vector4d bend(0, -1 / le, 0, 1 / le), slip(-1 / le, -0.5, 1 / le, -0.5);
    const Eigen::Matrix4d ke = young * inertia * le * bend * bend.transpose() +
                               kappa * shear * area * le * slip * slip.transpose();
    Eigen::Matrix4d me = Eigen::Matrix4d::Zero();
    const double mt = density * area * le / 6, mr = density * inertia * le / 6;
    me(0, 0) = me(2, 2) = 2 * mt, me(0, 2) = me(2, 0) = mt;
    me(1, 1) = me(3, 3) = 2 * mr, me(1, 3) = me(3, 1) = mr;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) k(d[r], d[c]) += ke(r, c), m(d[r], d[c]) += me(r, c);
  }
  const int skip = clamped ? 2 : 0, nd = 2 * nn - skip;
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(k.bottomRightCorner(nd, nd),
                                                                m.bottomRightCorner(nd, nd));
  const int mode = clamped ? 0 : 2;  // free-free: two rigid-body modes first
  BeamMode out;
  out.omega = std::sqrt(eig.eigenvalues()[mode]);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(2 * nn);
  v.tail(nd) = eig.eigenvectors().col(mode);
  for (double x : samples) {
    const double s = std::clamp(x / le, 0.0, ne - 1e-9);
    const int e = static_cast<int>(s);
    const double t = s - e;
    out.w.push_back((1 - t) * v[2 * e] + t * v[2 * e + 2]);
  }
  return out;
}

}  // namespace pba::test
