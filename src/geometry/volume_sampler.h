// Phyxel positions: a cubic lattice of edge `spacing`, symmetric about the centre of
// solid.bounds(), each point jittered uniformly by up to ±jitter·spacing per axis
// (0 <= jitter < 0.5), keeping the points the solid contains. With jitter > 0 one extra layer
// outside the bounds is included so points near the surface are as dense as inside.
//
// Randomness is counter-based: the jitter of lattice point (i, j, k) is a hash (SplitMix64)
// of (seed, i, j, k), so the result does not depend on evaluation order or OpenMP thread
// count. Output order: x fastest, then y, then z.
// Throws InputError for a non-positive spacing, jitter outside [0, 0.5) or a lattice of more
// than 2^31 points.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "geometry/solid.h"

namespace pba {

std::vector<Eigen::Vector3d> sample_volume(const Solid& solid, double spacing, double jitter,
                                           std::uint64_t seed);

}  // namespace pba
