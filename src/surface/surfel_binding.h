// How a surfel follows the phyxels (the displacement approach, docs/method.md "Surfaces"):
// it is bound to the strongest few phyxels of its body, with poly6 weights of the phyxels'
// supports normalised to sum 1, and moves with their first-order MLS field,
//   u_s = sum_j w_sj (u_j + (F_j - I)(m_s - X_j)),  F_s = sum_j w_sj F_j,
// from a rest anchor m_s (its axes mapped by F_s). Shared by SurfelDeformer and MultiSurface.
#pragma once

#include <array>
#include <span>
#include <utility>
#include <vector>

#include "sim/phyxels.h"

namespace pba {

constexpr int kBindingRow = 12;  // phyxels a surfel follows at most

// The phyxels of one surfel, ascending, and their weights (sum 1).
struct BindingRow {
  std::array<std::uint32_t, kBindingRow> phyxel{};
  std::array<double, kBindingRow> weight{};
  std::uint8_t count = 0;
  template <class A>
  void state(A& a) {  // sim/state_archive.h: member by member, without the padding
    a(phyxel, weight, count);
  }
};

// A row from candidate (phyxel, weight) pairs of positive weight: the strongest kBindingRow
// (ties to the lower index; the result does not depend on the candidates' order), sorted by
// phyxel, weights normalised. No candidates: the phyxel `nearest()` returns, weight 1.
template <typename Nearest>
BindingRow make_binding_row(std::vector<std::pair<std::uint32_t, double>>& candidates,
                            Nearest&& nearest);
BindingRow normalized_row(std::vector<std::pair<std::uint32_t, double>>& candidates);

// Displacement u_s of the rest point `m` bound by `row` and the interpolated gradient F_s, for
// phyxel rest positions `rest` and their gradients against them.
void bound_displacement(const BindingRow& row, const Phyxels& p, std::span<const Vec3> rest,
                        const std::vector<Mat3>& gradients, const Vec3& m, Vec3* u, Mat3* f);

// The inverse: the rest anchor of a surfel now at x with axes (a, b), bound by `row`, such that
// the displacement maps it back onto x (and F_s^-1 the axes); translation only where F_s is
// degenerate.
void bound_anchor(const BindingRow& row, const Phyxels& p, std::span<const Vec3> rest,
                  const std::vector<Mat3>& gradients, const Vec3& x, const Vec3& a, const Vec3& b,
                  Vec3* anchor, Vec3* anchor_a, Vec3* anchor_b);

template <typename Nearest>
BindingRow make_binding_row(std::vector<std::pair<std::uint32_t, double>>& candidates,
                            Nearest&& nearest) {
  if (candidates.empty()) candidates.emplace_back(nearest(), 1.0);
  return normalized_row(candidates);
}

}  // namespace pba
