#include "geometry/volume_sampler.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "util/error.h"
#include "util/text.h"

namespace pba {

namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// A cell with some of it inside: its index, volume, centroid and own second moment
// (sum of v (x - centroid)(x - centroid)^T over the part inside, about its centroid).
struct Cell {
  std::int64_t key = 0;
  double volume = 0;
  Vec3 centroid = Vec3::Zero();
  Mat3 moment = Mat3::Zero();
  int target = -1;  // merged into this cell (index into the cell list); -1 = kept
};

// Adds b's volume and moment to a (parallel-axis theorem about the combined centroid).
void absorb(Cell& a, const Cell& b) {
  const double v = a.volume + b.volume;
  const Vec3 c = (a.volume * a.centroid + b.volume * b.centroid) / v;
  const Vec3 da = a.centroid - c, db = b.centroid - c;
  a.moment += b.moment + a.volume * da * da.transpose() + b.volume * db * db.transpose();
  a.centroid = c;
  a.volume = v;
}

// Symmetric square root of a symmetric positive semi-definite matrix.
Mat3 sqrt_spd(const Mat3& m) {
  const Eigen::SelfAdjointEigenSolver<Mat3> es(m);
  return es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal() *
         es.eigenvectors().transpose();
}

// The symmetric positive definite A with A points A = solid (both symmetric positive
// definite); identity where `points` is (nearly) singular, e.g. a single layer of cells.
Mat3 moment_map(const Mat3& points, const Mat3& solid) {
  const Eigen::SelfAdjointEigenSolver<Mat3> es(points);
  const Vec3 ev = es.eigenvalues();
  if (!(ev.minCoeff() > 1e-9 * ev.maxCoeff())) return Mat3::Identity();
  const Mat3 q = es.eigenvectors();
  const Mat3 p = q * ev.cwiseSqrt().asDiagonal() * q.transpose();
  const Mat3 p_inv = q * ev.cwiseSqrt().cwiseInverse().asDiagonal() * q.transpose();
  return p_inv * sqrt_spd(p * solid * p) * p_inv;
}

// The lattice of cells over the solid's bounds: about `spacing` apart, a whole number of
// cells along each axis.
struct Lattice {
  Vec3 origin;
  Eigen::Vector3i n;
  Vec3 h;  // cell size
  std::int64_t key(int i, int j, int k) const {
    return (static_cast<std::int64_t>(k) * n.y() + j) * n.x() + i;
  }
};

Lattice make_lattice(const Aabb& box, double spacing) {
  const Vec3 extent = box.max - box.min;
  Lattice l;
  l.origin = box.min;
  double total = 1.0;
  for (int a = 0; a < 3; ++a) {
    const double count = std::max(1.0, std::round(extent[a] / spacing));
    total *= count;
    if (!(total < 2147483648.0))
      throw InputError("phyxel_spacing " + format_limit(spacing) + " gives more than 2^31 " +
                       "lattice cells in the object's bounding box " + format_limit(extent[0]) +
                       " x " + format_limit(extent[1]) + " x " + format_limit(extent[2]) + " m");
    l.n[a] = static_cast<int>(count);
    l.h[a] = extent[a] / count;
  }
  if (!(l.h.minCoeff() > 0.0)) throw InputError("the object has no volume to sample");
  return l;
}

// Cell (i, j, k) sub-sampled m^3 times: the part inside, if any is.
std::optional<Cell> subsample_cell(const Solid& solid, const Lattice& l, int i, int j, int k,
                                   int m) {
  const Vec3 sub = l.h / m;
  const double sub_volume = sub.prod();
  // A full cell's own second moment: the sub-points' spread plus each sub-cell's own.
  const Vec3 sub_own = sub.cwiseProduct(sub) / 12.0;
  const Vec3 origin = l.origin + Vec3(i, j, k).cwiseProduct(l.h);
  Cell cell;
  cell.key = l.key(i, j, k);
  int inside = 0;
  Vec3 s1 = Vec3::Zero();
  Mat3 s2 = Mat3::Zero();
  for (int c = 0; c < m; ++c)
    for (int b = 0; b < m; ++b)
      for (int a = 0; a < m; ++a) {
        // Offsets from the cell centre (small numbers: no cancellation in the moments).
        const Vec3 u = (Vec3(a, b, c) + Vec3::Constant(0.5 - 0.5 * m)).cwiseProduct(sub);
        if (!solid.contains(origin + 0.5 * l.h + u)) continue;
        ++inside;
        s1 += u;
        s2 += u * u.transpose();
      }
  if (inside == 0) return std::nullopt;
  cell.volume = inside * sub_volume;
  const Vec3 mean = s1 / inside;
  cell.centroid = origin + 0.5 * l.h + mean;
  cell.moment = sub_volume * (s2 - inside * mean * mean.transpose());
  cell.moment.diagonal() += cell.volume * sub_own;
  return cell;
}

// The cells with some of the solid inside, in key order: one slab of cells per z layer, in
// parallel; slabs in order.
std::vector<Cell> inside_cells(const Solid& solid, const Lattice& l, int m) {
  std::vector<std::vector<Cell>> slabs(l.n.z());
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < l.n.z(); ++k) {
    for (int j = 0; j < l.n.y(); ++j)
      for (int i = 0; i < l.n.x(); ++i) {
        if (const std::optional<Cell> cell = subsample_cell(solid, l, i, j, k, m))
          slabs[k].push_back(*cell);
      }
  }
  std::vector<Cell> cells;
  for (const auto& slab : slabs) cells.insert(cells.end(), slab.begin(), slab.end());
  return cells;
}

// Cells under `keep` volume merge into their fullest kept neighbour (keys are sorted: binary
// search).
void merge_small_cells(std::vector<Cell>& cells, const Lattice& l, double keep) {
  const Eigen::Vector3i& n = l.n;
  auto find = [&](std::int64_t key) -> int {
    const auto it = std::lower_bound(cells.begin(), cells.end(), key,
                                     [](const Cell& c, std::int64_t k) { return c.key < k; });
    return it != cells.end() && it->key == key ? static_cast<int>(it - cells.begin()) : -1;
  };
  for (std::size_t c = 0; c < cells.size(); ++c) {
    if (cells[c].volume >= keep) continue;
    const std::int64_t key = cells[c].key;
    const int i = static_cast<int>(key % n.x()), j = static_cast<int>(key / n.x() % n.y()),
              k = static_cast<int>(key / (static_cast<std::int64_t>(n.x()) * n.y()));
    int best = -1;
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int ii = i + di, jj = j + dj, kk = k + dk;
          if ((di | dj | dk) == 0 || ii < 0 || jj < 0 || kk < 0 || ii >= n.x() || jj >= n.y() ||
              kk >= n.z())
            continue;
          const int o = find(l.key(ii, jj, kk));
          if (o < 0 || cells[o].volume < keep) continue;
          if (best < 0 || cells[o].volume > cells[best].volume) best = o;  // ties: first key
        }
    cells[c].target = best;
  }
  for (const Cell& c : cells)
    if (c.target >= 0) absorb(cells[c.target], c);
}

// The affine map about the centre that gives the phyxels the solid's second moment (the
// points' own plus the cells' own, `own`).
void match_second_moments(VolumeSamples& out, const Vec3& centre, const Mat3& own) {
  Mat3 points = Mat3::Zero();
  for (std::size_t i = 0; i < out.position.size(); ++i) {
    const Vec3 d = out.position[i] - centre;
    points += out.volume[i] * d * d.transpose();
  }
  const Mat3 a = moment_map(points, points + own);
  for (Vec3& x : out.position) x = centre + a * (x - centre);
}

}  // namespace

VolumeSamples sample_volume(const Solid& solid, double spacing,
                            const VolumeSamplerOptions& options) {
  if (!(spacing > 0.0) || !std::isfinite(spacing))
    throw InputError("volume sample spacing must be positive and finite, got " +
                     format_limit(spacing));
  if (options.subsamples < 1) throw InternalError("volume sampler: subsamples must be >= 1");
  const Lattice lattice = make_lattice(solid.bounds(), spacing);

  // 1. Sub-sample every cell. 2. Small cells merge into a neighbour.
  std::vector<Cell> cells = inside_cells(solid, lattice, options.subsamples);
  merge_small_cells(cells, lattice, options.min_fraction * lattice.h.prod());
  VolumeSamples out;
  out.cell = lattice.h;
  Vec3 first = Vec3::Zero();
  double volume = 0;
  Mat3 own = Mat3::Zero();
  for (const Cell& c : cells) {
    if (c.target >= 0) continue;
    out.position.push_back(c.centroid);
    out.volume.push_back(c.volume);
    volume += c.volume;
    first += c.volume * c.centroid;
    own += c.moment;
  }

  // 3. The affine map that gives the phyxels the solid's second moment about the centre.
  if (options.match_second_moments && out.position.size() >= 4)
    match_second_moments(out, first / volume, own);

  // 4. Volumes of the sub-sampled solid, scaled to the solid's exact volume.
  const double scale = solid.volume() / volume;
  for (double& v : out.volume) v *= scale;
  return out;
}

}  // namespace pba
