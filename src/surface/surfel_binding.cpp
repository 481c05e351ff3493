#include "surface/surfel_binding.h"

#include <algorithm>

namespace pba {

BindingRow normalized_row(std::vector<std::pair<std::uint32_t, double>>& row) {
  if (static_cast<int>(row.size()) > kBindingRow) {
    std::nth_element(row.begin(), row.begin() + kBindingRow, row.end(), [](auto& a, auto& c) {
      return a.second > c.second || (a.second == c.second && a.first < c.first);
    });
    row.resize(kBindingRow);
  }
  std::sort(row.begin(), row.end());
  double sum = 0;
  for (const auto& [j, w] : row) sum += w;
  BindingRow out;
  out.count = static_cast<std::uint8_t>(row.size());
  for (std::size_t k = 0; k < row.size(); ++k) {
    out.phyxel[k] = row[k].first;
    out.weight[k] = row[k].second / sum;
  }
  return out;
}

void bound_displacement(const BindingRow& row, const Phyxels& p, std::span<const Vec3> rest,
                        const std::vector<Mat3>& gradients, const Vec3& m, Vec3* u, Mat3* f) {
  Vec3 us = Vec3::Zero();
  Mat3 fs = Mat3::Zero();
  for (int k = 0; k < row.count; ++k) {
    const std::uint32_t j = row.phyxel[k];
    const double w = row.weight[k];
    const Mat3& fj = gradients[j];
    const Vec3 uj = p.position[j] - rest[j];
    // First order: u_j + (F_j - I)(m - X_j), exact for affine motion.
    us += w * (uj + (fj - Mat3::Identity()) * (m - rest[j]));
    fs += w * fj;
  }
  *u = us;
  *f = fs;
}

void bound_anchor(const BindingRow& row, const Phyxels& p, std::span<const Vec3> rest,
                  const std::vector<Mat3>& gradients, const Vec3& x, const Vec3& a, const Vec3& b,
                  Vec3* anchor, Vec3* anchor_a, Vec3* anchor_b) {
  // x = sum_j w_j (x_j + F_j (m - X_j)) = c + F_s m with c = sum_j w_j (x_j - F_j X_j).
  Mat3 fs = Mat3::Zero();
  Vec3 c = Vec3::Zero(), u = Vec3::Zero();
  for (int k = 0; k < row.count; ++k) {
    const double w = row.weight[k];
    const std::uint32_t j = row.phyxel[k];
    fs += w * gradients[j];
    c += w * (p.position[j] - gradients[j] * rest[j]);
    u += w * (p.position[j] - rest[j]);
  }
  if (std::abs(fs.determinant()) > 1e-6) {
    const Mat3 inv = fs.inverse();
    *anchor = inv * (x - c);
    *anchor_a = inv * a;
    *anchor_b = inv * b;
  } else {  // degenerate gradient: translation only
    *anchor = x - u;
    *anchor_a = a;
    *anchor_b = b;
  }
}

}  // namespace pba
