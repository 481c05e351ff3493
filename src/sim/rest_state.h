// Builds everything that depends on the rest state: r_bar, support h, neighbours, A^-1 and the
// MLS vectors d_ij, plus the reverse adjacency used to gather forces.
#pragma once

#include <vector>

#include "sim/phyxels.h"

namespace pba {

struct RestStateSettings {
  double support_factor = 1.5;    // h_i = support_factor * r_bar_i (see docs/physics.md)
  double min_eigen_ratio = 1e-3;  // A is ill-conditioned below this eigenvalue ratio
  int max_growth = 4;             // times h_i is grown by `growth` before regularising
  double growth = 1.3;
  // Second-order (bias-free) gradient where the first-order fit's bias |C| exceeds
  // second_order_min_bias * h: surface rows (0.32..0.95 on lattices with jitter 0..0.2), not
  // interior ones (0 unjittered, at most 0.24 with jitter 0.2), which keep the cheaper linear
  // row. Quadratic directions below second_order_min_eigen_ratio of the largest are left out
  // (see mls.h); rows whose stiffness sum_j |d_ij|^2 would more than double stay linear
  // (docs/physics.md has the measurements behind these three numbers).
  bool second_order = true;
  double second_order_min_bias = 0.3;
  double second_order_min_eigen_ratio = 0.03;
  double second_order_max_stiffness = 2.0;  // sum_j |d_ij|^2 over the linear row's, at most
  // A rebase rebuilds a row only where its neighbours may have moved, relative to it, by more
  // than rebase_keep * h_i since the row was built (sim/reference_update.h); 0 rebuilds every
  // row of a rebased body, as a full build would.
  double rebase_keep = 1e-3;
  // Neighborhoods::rest_sum and rest_moment, which the hourglass term needs (set by the
  // simulator when a material has hourglass control; 72 B per phyxel).
  bool hourglass_sums = false;
};

struct RestStateReport {
  double neighbors_mean = 0;
  std::size_t neighbors_min = 0, neighbors_max = 0;
  std::size_t grown = 0;         // phyxels whose support had to grow for a well-posed A
  std::size_t regularized = 0;   // phyxels left with a regularised A^-1 (sheets, rods)
  std::size_t second_order = 0;  // phyxels with the second-order gradient
  std::vector<std::uint32_t> regularized_ids;  // the first few, for reporting
};

// `body_begin` has one entry per body plus the end: phyxels of body b are
// [body_begin[b], body_begin[b+1]) and only see each other. `body_k` is the neighbour count
// r_bar is measured over, per body.
RestStateReport build_rest_state(Phyxels& p, Neighborhoods& nb,
                                 const std::vector<std::size_t>& body_begin,
                                 const std::vector<int>& body_k, const RestStateSettings& s);

// The same for the rows with rebuild[i] != 0 only (one flag per phyxel; reference update,
// sim/reference_update.h): the other rows keep their neighbours, r_bar, h, A^-1 and hourglass scale
// as they are in `nb` and p, and only their w~_ij follow the new rest positions; the arrays, the
// MLS sums and the reverse adjacency are reassembled for all. The report covers the rebuilt rows.
RestStateReport rebuild_rest_state(Phyxels& p, Neighborhoods& nb,
                                   const std::vector<std::size_t>& body_begin,
                                   const std::vector<int>& body_k, const RestStateSettings& s,
                                   const std::vector<std::uint8_t>& rebuild);

}  // namespace pba
