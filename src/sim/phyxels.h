// Phyxel state as structure-of-arrays (PAPER.md "Phyxels"). Rest-state data is fixed except
// when a reference update (flow) rewrites it; the simulator owns the only instance.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

namespace pba {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// Per-object material in simulator units (Lamé parameters precomputed).
struct MaterialParams {
  double density = 1000.0;        // kg/m^3
  double young = 1.0e7;           // Pa
  double poisson = 0.3;           // -
  double volume_stiffness = 0.0;  // Pa, k_v of the volume-conservation term
  double damping = 0.0;           // s, Kelvin-Voigt retardation time (strain-rate damping)
  double hourglass = 0.0;         // -, zero-energy-mode control strength (times E)

  double lambda() const { return young * poisson / ((1 + poisson) * (1 - 2 * poisson)); }
  double mu() const { return young / (2 * (1 + poisson)); }
  // Dilatational wave speed sqrt((lambda + 2 mu + k_v) / rho): what limits the explicit step.
  double wave_speed() const;
};

// Rest-state neighbourhoods in compressed rows: neighbours of i are
// index[offset[i] .. offset[i+1]) with MLS vectors d[...] (PAPER.md d_ij = A_i^-1 x_ij w_ij).
struct Neighborhoods {
  std::vector<std::uint32_t> offset;  // size n + 1
  std::vector<std::uint32_t> index;   // neighbour j of each edge
  std::vector<std::uint32_t> source;  // phyxel i that owns each edge
  std::vector<Vec3> d;                // d_ij per edge
  std::vector<double> weight;         // w_ij / sum_j w_ij per edge (hourglass term)
  // Reverse adjacency for gathering: edges (i -> j) grouped by j, sorted by i.
  std::vector<std::uint32_t> reverse_offset;  // size n + 1
  std::vector<std::uint32_t> reverse_edge;    // edge id e with index[e] == j

  std::size_t edge_count() const { return index.size(); }
};

struct Phyxels {
  // Rest state.
  std::vector<Vec3> rest;            // x_i
  std::vector<double> mass;          // m_i, fixed for the whole run
  std::vector<double> volume;        // v_i
  std::vector<double> support;       // h_i
  std::vector<double> mean_spacing;  // r_bar_i
  std::vector<std::uint16_t> body;   // object index
  std::vector<std::uint8_t> pinned;  // 1 = held at its rest position
  // Dynamic state.
  std::vector<Vec3> position;  // x_i + u_i
  std::vector<Vec3> velocity;
  std::vector<Vec3> force;

  std::size_t size() const { return rest.size(); }
};

}  // namespace pba
