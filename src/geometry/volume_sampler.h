// Phyxels that carry the solid's mass distribution: one per cell of a cell-centred lattice that
// tiles the solid's bounds exactly (round(extent / spacing) cells per axis, at least one, so the
// cell edge is within half a cell of `spacing` per axis), each weighted by the part of its cell
// inside the solid.
//
//  1. Every cell is sub-sampled by a regular grid of `subsamples`^3 points tested with
//     solid.contains(): the fraction inside gives the cell's volume, the inside points' mean its
//     centroid, their spread its own second moment.
//  2. A cell with less than `min_fraction` of its volume inside gives its volume, centroid and
//     moment to the neighbouring cell (of 26) with the largest fraction that is kept (ties: the
//     lowest cell index); a phyxel of tiny mass would set a tiny stable step. A cell with no
//     kept neighbour stays a phyxel of its own: no mass is ever dropped.
//  3. Each phyxel sits at the centroid of the inside part of its cell(s). One point per cell
//     integrates linear fields exactly but misses every cell's own second moment (the midpoint
//     rule: a box n cells thick has (1 - 1/n^2) of its second moment, and so of its rotational
//     inertia and bending stiffness). `match_second_moments` applies the symmetric affine map
//     about the centre of mass that makes the phyxels' second moment equal to the sub-sampled
//     solid's (for a box n cells thick a stretch of n / sqrt(n^2 - 1) through it).
//  4. Volumes are scaled so they sum to solid.volume() exactly.
//
// Deterministic and independent of the OpenMP thread count (slabs of cells in parallel, every
// sum in a fixed order). Output order: cell order, x fastest, then y, then z.
// Throws InputError for a non-positive spacing or a lattice of more than 2^31 cells.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "geometry/solid.h"

namespace pba {

struct VolumeSamplerOptions {
  int subsamples = 4;                // per cell edge, >= 1
  double min_fraction = 0.25;        // of a cell inside, below which it merges into a neighbour
  bool match_second_moments = true;  // step 3
};

struct VolumeSamples {
  std::vector<Eigen::Vector3d> position;
  std::vector<double> volume;  // m^3 of solid each phyxel stands for; sums to solid.volume()
  Eigen::Vector3d cell = Eigen::Vector3d::Zero();  // cell edge per axis
};

VolumeSamples sample_volume(const Solid& solid, double spacing,
                            const VolumeSamplerOptions& options = {});

}  // namespace pba
