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
};

struct RestStateReport {
  double neighbors_mean = 0;
  std::size_t neighbors_min = 0, neighbors_max = 0;
  std::size_t grown = 0;        // phyxels whose support had to grow for a well-posed A
  std::size_t regularized = 0;  // phyxels left with a regularised A^-1 (sheets, rods)
  std::vector<std::uint32_t> regularized_ids;  // the first few, for reporting
};

// `body_begin` has one entry per body plus the end: phyxels of body b are
// [body_begin[b], body_begin[b+1]) and only see each other. `body_k` is the neighbour count
// r_bar is measured over, per body.
RestStateReport build_rest_state(Phyxels& p, Neighborhoods& nb,
                                 const std::vector<std::size_t>& body_begin,
                                 const std::vector<int>& body_k, const RestStateSettings& s);

// The same for the bodies with rebuild[b] != 0 only (reference update, sim/reference_update.h):
// the other bodies keep their rows, r_bar, h and A^-1 as they are in `nb`; the arrays and the
// reverse adjacency are reassembled for all. The report covers the rebuilt bodies.
RestStateReport rebuild_rest_state(Phyxels& p, Neighborhoods& nb,
                                   const std::vector<std::size_t>& body_begin,
                                   const std::vector<int>& body_k, const RestStateSettings& s,
                                   const std::vector<std::uint8_t>& rebuild);

}  // namespace pba
