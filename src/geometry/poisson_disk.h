// Poisson-disk sampling of a surface by elimination (dart throwing over a fixed list of
// candidates): candidates drawn area-uniformly at random are visited in order and each is
// kept unless a kept one lies closer than `radius` (Euclidean, in 3D, so samples near a
// crease or edge also keep their distance across it).
//
// With about 24 candidates per radius^2 of area, a hole of radius radius/2 stays free of
// candidates with probability exp(-24 pi / 4) ~ 6e-9, so every surface point lies within
// 1.5 radius of a sample (in practice within radius); kept samples number about
// 0.7 area / radius^2 (random sequential adsorption density).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "geometry/random.h"
#include "geometry/solid.h"

namespace pba {

// Candidates per radius^2 of surface area.
inline constexpr double kPoissonCandidatesPerArea = 24.0;

// Number of candidates to draw for a surface of the given area; throws InputError when the
// spacing is so small that this would not fit in memory.
std::size_t poisson_candidate_count(double area, double radius);

// Keeps a subset of `candidates` (in their order) whose pairwise distances are >= radius.
std::vector<SurfacePoint> poisson_disk_eliminate(const std::vector<SurfacePoint>& candidates,
                                                 double radius);

// Draws poisson_candidate_count(area, radius) points from `draw(Random&)` with a stream
// seeded by `seed`, then eliminates them.
template <typename Draw>
std::vector<SurfacePoint> poisson_disk_sample(double area, double radius, std::uint64_t seed,
                                              Draw&& draw) {
  const std::size_t n = poisson_candidate_count(area, radius);
  Random rng(seed);
  std::vector<SurfacePoint> candidates;
  candidates.reserve(n);
  for (std::size_t i = 0; i < n; ++i) candidates.push_back(draw(rng));
  return poisson_disk_eliminate(candidates, radius);
}

}  // namespace pba
