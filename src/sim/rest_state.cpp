#include "sim/rest_state.h"

#include <malloc.h>

#include <algorithm>
#include <memory>
#include <numeric>

#include "sim/kernel.h"
#include "sim/mls.h"
#include "util/point_index.h"

namespace pba {

namespace {
// What the search found for one phyxel, until it is copied into Neighborhoods. Small (a 1M
// phyxel job holds a million of them next to the arrays): N_i only for second-order rows, and
// the neighbours freed once copied.
struct Row {
  std::vector<std::uint32_t> j;      // global indices
  Mat3 moment_inverse;               // M_i
  std::unique_ptr<Mat36> quadratic;  // N_i of a second-order row; null for a linear one
  double kept_hourglass_scale = 0;
  std::uint32_t count = 0;  // neighbours (j.size() before j is freed)
  bool grown = false, regularized = false;
  bool kept = false;  // copied from the previous rest state (rebuild_rest_state)
};

// A row the reference update leaves alone keeps its neighbours, M_i, N_i and hourglass scale as
// they are in `nb` (its r_bar and h stay in p).
void keep_row(const Neighborhoods& nb, std::size_t i, Row& row) {
  row.kept = true;
  row.j.assign(nb.index.begin() + nb.offset[i], nb.index.begin() + nb.offset[i + 1]);
  row.moment_inverse = nb.moment_inverse[i];
  row.kept_hourglass_scale = nb.hourglass_scale[i];
  if (const std::uint32_t quad = nb.quadratic_row[i]; quad != Neighborhoods::kNoQuadratic)
    row.quadratic = std::make_unique<Mat36>(nb.quadratic[quad]);
}

// The neighbour search of row i of a body whose rest positions are `pts` (body-local index li):
// r_bar over its k nearest, then the support grown until A is well-posed (or max_growth), A^-1
// and, where the first-order fit is biased, the second-order stencil.
void find_row(Phyxels& p, const PointIndex& index, std::span<const Vec3> pts, std::size_t first,
              std::size_t li, int k, const RestStateSettings& s, Row& row) {
  const std::size_t i = first + li;
  const std::vector<double> dist = index.nearest_distances(pts[li], k, li);
  const double rbar =
      dist.empty() ? 0.0 : std::accumulate(dist.begin(), dist.end(), 0.0) / dist.size();
  double h = s.support_factor * rbar;
  MomentInverse inv;
  for (int attempt = 0;; ++attempt) {
    index.within(pts[li], h, li, row.j);
    for (auto& j : row.j) j += first;
    inv = invert_moment_matrix(p.rest[i], row.j, p.rest, h, s.min_eigen_ratio);
    if (!inv.regularized || attempt == s.max_growth || h <= 0) break;
    h *= s.growth;
    row.grown = true;
  }
  SecondOrderStencil second;
  if (s.second_order && !inv.regularized)
    second = second_order_stencil(p.rest[i], row.j, p.rest, h, s.second_order_min_bias,
                                  s.second_order_min_eigen_ratio, s.second_order_max_stiffness);
  // d_ij = A^-1 x w = (c A^-1) x w~ with w = c w~: fold the kernel constant into M_i.
  row.moment_inverse = second.used ? second.linear : poly6_constant(h) * inv.a_inv;
  if (second.used) row.quadratic = std::make_unique<Mat36>(second.quadratic);
  row.regularized = inv.regularized;
  p.mean_spacing[i] = rbar;
  p.support[i] = h;
}

// The rows of one body [first, last): searched anew where `rebuild` is null or flags them, kept
// from `nb` otherwise. Rows are independent: in parallel, each writes its own.
void body_rows(Phyxels& p, const Neighborhoods& nb, std::size_t first, std::size_t last, int k,
               const RestStateSettings& s, const std::vector<std::uint8_t>* rebuild,
               std::vector<Row>& rows) {
  std::vector<std::uint32_t> search;  // body-local rows to search
  for (std::size_t i = first; i < last; ++i)
    if (!rebuild || (*rebuild)[i])
      search.push_back(static_cast<std::uint32_t>(i - first));
    else
      keep_row(nb, i, rows[i]);
  if (search.empty()) return;
  std::span<const Vec3> pts(p.rest.data() + first, last - first);
  const PointIndex index(pts);
#pragma omp parallel for schedule(dynamic, 64)
  for (std::ptrdiff_t r = 0; r < static_cast<std::ptrdiff_t>(search.size()); ++r)
    find_row(p, index, pts, first, search[r], k, s, rows[first + search[r]]);
}

// Bonds shorter than kMinHourglassBond r_bar weigh in the hourglass scale as if that long: after
// reference updates two phyxels can come to rest almost on top of each other, and 1 / |x|^2 made
// the row stiffer without bound (omega_max 45x in plastic_bar). Never binds on the initial
// lattices (jitter <= 0.3 keeps every pair >= 0.4 spacings = 0.32 r_bar apart).
constexpr double kMinHourglassBond = 0.3;

// The forward arrays: offsets, neighbours, w~_ij, M_i and the hourglass scale (and sums), then
// the second-order rows' N_i.
void assemble_rows(const Phyxels& p, std::vector<Row>& rows, Neighborhoods& nb, bool sums,
                   RestStateReport& report) {
  const std::size_t n = rows.size();
  nb.offset.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) nb.offset[i + 1] = nb.offset[i] + rows[i].j.size();
  const std::size_t edges = nb.offset[n];
  nb.index.resize(edges);
  nb.weight.resize(edges);
  nb.moment_inverse.resize(n);
  nb.hourglass_scale.resize(n);
  nb.rest_sum.resize(sums ? n : 0);
  nb.rest_moment.resize(sums ? n : 0);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(n); ++i) {
    Row& row = rows[i];
    // The force pass reads w~_ij instead of re-deriving it every step (kept rows too: their
    // edges move in the arrays).
    const double h2 = p.support[i] * p.support[i];
    const double floor =
        kMinHourglassBond * kMinHourglassBond * p.mean_spacing[i] * p.mean_spacing[i];
    double wsum = 0, wbond = 0;  // sum_j w~_ij and sum_j w~_ij / max(|x_ij|^2, floor)
    Vec3 xsum = Vec3::Zero();
    Vec6 qsum = Vec6::Zero();
    for (std::size_t k = 0; k < row.j.size(); ++k) {
      const Vec3 x = p.rest[row.j[k]] - p.rest[i];
      const double r2 = x.squaredNorm(), w = Neighborhoods::kernel_shape(r2, h2);
      nb.index[nb.offset[i] + k] = row.j[k];
      nb.weight[nb.offset[i] + k] = w;
      wsum += w;
      wbond += w / std::max(r2, floor);
      if (sums) xsum += w * x, qsum += w * quadratic_monomials(x);
    }
    if (sums) nb.rest_sum[i] = xsum, nb.rest_moment[i] = qsum;
    row.count = static_cast<std::uint32_t>(row.j.size());
    std::vector<std::uint32_t>().swap(row.j);
    nb.moment_inverse[i] = row.moment_inverse;
    const double scale = wsum > 0 ? 1.0 / wsum : 0.0;
    nb.hourglass_scale[i] = row.kept ? row.kept_hourglass_scale : scale * scale * wbond;
  }

  nb.quadratic_row.assign(n, Neighborhoods::kNoQuadratic);
  nb.quadratic.clear();
  for (std::size_t i = 0; i < n; ++i)
    if (rows[i].quadratic) {
      nb.quadratic_row[i] = static_cast<std::uint32_t>(nb.quadratic.size());
      nb.quadratic.push_back(*rows[i].quadratic);
      report.second_order += !rows[i].kept;
    }
}

// sum_j d_ij = M_i sum_j w~_ij x_ij + N_i sum_j w~_ij q(x_ij) = -d_ii, for the own forces.
void set_mls_sums(const Phyxels& p, Neighborhoods& nb) {
  const std::size_t n = p.size();
  nb.mls_sum.resize(n);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(n); ++i) {
    Vec3 wx = Vec3::Zero();
    Vec6 wq = Vec6::Zero();
    for (std::uint32_t e = nb.offset[i]; e < nb.offset[i + 1]; ++e) {
      const Vec3 x = p.rest[nb.index[e]] - p.rest[i];
      wx += nb.weight[e] * x;
      wq += nb.weight[e] * quadratic_monomials(x);
    }
    nb.mls_sum[i] = nb.moment_inverse[i] * wx;
    if (const std::uint32_t quad = nb.quadratic_row[i]; quad != Neighborhoods::kNoQuadratic)
      nb.mls_sum[i] += nb.quadratic[quad] * wq;
  }
}

// Neighborhoods::quadratic_mls: d_ij = w~_ij (M_i x_ij + N_i q(x_ij)) of the second-order rows'
// edges, two edges' lanes interleaved.
void set_quadratic_mls(const Phyxels& p, Neighborhoods& nb) {
  const std::size_t n = p.size();
  nb.quadratic_mls_offset.assign(nb.quadratic.size(), 0);
  std::size_t size = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (const std::uint32_t quad = nb.quadratic_row[i]; quad != Neighborhoods::kNoQuadratic) {
      nb.quadratic_mls_offset[quad] = static_cast<std::uint32_t>(size);
      size += 6 * ((nb.offset[i + 1] - nb.offset[i] + 1) / 2);
    }
  nb.quadratic_mls.assign(size, 0.0);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(n); ++i) {
    const std::uint32_t quad = nb.quadratic_row[i];
    if (quad == Neighborhoods::kNoQuadratic) continue;
    double* out = nb.quadratic_mls.data() + nb.quadratic_mls_offset[quad];
    for (std::uint32_t e = nb.offset[i]; e < nb.offset[i + 1]; ++e) {
      const Vec3 x = p.rest[nb.index[e]] - p.rest[i];
      const Vec3 d =
          nb.weight[e] * (nb.moment_inverse[i] * x + nb.quadratic[quad] * quadratic_monomials(x));
      const std::uint32_t k = e - nb.offset[i];
      for (int c = 0; c < 3; ++c) out[6 * (k / 2) + 2 * c + k % 2] = d[c];
    }
  }
}

// Reverse adjacency, grouped by target j; in each group the sources i with linear rows
// first, then those with second-order rows, each ascending (counting sort, two passes), so
// the gather's pairs of entries are all of one kind but one.
void set_reverse_adjacency(Neighborhoods& nb) {
  const std::size_t n = nb.offset.size() - 1, edges = nb.edge_count();
  nb.reverse_offset.assign(n + 1, 0);
  for (std::size_t e = 0; e < edges; ++e) ++nb.reverse_offset[nb.index[e] + 1];
  for (std::size_t j = 0; j < n; ++j) nb.reverse_offset[j + 1] += nb.reverse_offset[j];
  nb.reverse_source.resize(edges);
  std::vector<std::uint32_t> fill(nb.reverse_offset.begin(), nb.reverse_offset.end() - 1);
  nb.reverse_edge.resize(edges);
  for (const bool second : {false, true})
    for (std::size_t i = 0; i < n; ++i) {
      if ((nb.quadratic_row[i] != Neighborhoods::kNoQuadratic) != second) continue;
      for (std::uint32_t e = nb.offset[i]; e < nb.offset[i + 1]; ++e) {
        const std::uint32_t j = nb.index[e], r = fill[j]++;
        nb.reverse_source[r] = static_cast<std::uint32_t>(i);
        nb.reverse_edge[r] = e;
      }
    }
}

// Neighbour counts, grown and regularised rows of the rows built anew (kept ones left out).
void count_rows(const std::vector<Row>& rows, RestStateReport& report) {
  const std::size_t n = rows.size();
  std::size_t total = 0;
  report.neighbors_min = n ? SIZE_MAX : 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (rows[i].kept) continue;
    const std::size_t c = rows[i].count;
    total += c;
    report.neighbors_min = std::min(report.neighbors_min, c);
    report.neighbors_max = std::max(report.neighbors_max, c);
    if (rows[i].grown) ++report.grown;
    if (rows[i].regularized) {
      ++report.regularized;
      if (report.regularized_ids.size() < 8) report.regularized_ids.push_back(i);
    }
  }
  std::size_t counted = 0;
  for (const Row& row : rows) counted += !row.kept;
  if (counted == 0) report.neighbors_min = 0;
  report.neighbors_mean = counted ? static_cast<double>(total) / counted : 0.0;
}

RestStateReport build(Phyxels& p, Neighborhoods& nb, const std::vector<std::size_t>& body_begin,
                      const std::vector<int>& body_k, const RestStateSettings& s,
                      const std::vector<std::uint8_t>* rebuild) {
  const std::size_t n = p.size();
  if (!rebuild) {
    p.support.assign(n, 0.0);
    p.mean_spacing.assign(n, 0.0);
  }
  std::vector<Row> rows(n);
  for (std::size_t b = 0; b + 1 < body_begin.size(); ++b)
    body_rows(p, nb, body_begin[b], body_begin[b + 1], body_k[b], s, rebuild, rows);
  RestStateReport report;
  assemble_rows(p, rows, nb, s.hourglass_sums, report);
  count_rows(rows, report);
  std::vector<Row>().swap(rows);  // before the reverse arrays: a lower peak of memory
  // The rows' neighbour lists were a million small arrays at 1M phyxels, most made on the
  // OpenMP threads in their own malloc arenas; freed, glibc keeps those pages resident (about
  // 100 B per phyxel, under every array allocated after them), so they are given back here.
  malloc_trim(0);
  set_mls_sums(p, nb);
  set_quadratic_mls(p, nb);
  set_reverse_adjacency(nb);
  return report;
}
}  // namespace

RestStateReport build_rest_state(Phyxels& p, Neighborhoods& nb,
                                 const std::vector<std::size_t>& body_begin,
                                 const std::vector<int>& body_k, const RestStateSettings& s) {
  return build(p, nb, body_begin, body_k, s, nullptr);
}

RestStateReport rebuild_rest_state(Phyxels& p, Neighborhoods& nb,
                                   const std::vector<std::size_t>& body_begin,
                                   const std::vector<int>& body_k, const RestStateSettings& s,
                                   const std::vector<std::uint8_t>& rebuild) {
  return build(p, nb, body_begin, body_k, s, &rebuild);
}

}  // namespace pba
