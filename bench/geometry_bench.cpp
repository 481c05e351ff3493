// Geometry throughput: mesh inside test (generalized winding number), volume and surface
// sampling. Run: ./build/bench/geometry_bench [--benchmark_filter=...]; OMP_NUM_THREADS picks
// the thread count of the parallel loops.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <random>

#include "geometry/mesh_loader.h"
#include "geometry/solid.h"
#include "geometry/volume_sampler.h"
#include "geometry/winding_number.h"

namespace {

const std::string kBunny = std::string(PBA_SOURCE_DIR) + "/assets/bunny.obj";

std::vector<Eigen::Vector3d> random_points(const pba::Aabb& box, int n) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> p(n);
  for (auto& q : p)
    q = box.min + (box.max - box.min).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
  return p;
}

// 100k uniform points in the bounding box, queried in an OpenMP loop.
void BM_BunnyContains(benchmark::State& state) {
  const auto bunny = pba::make_mesh_solid(pba::load_mesh(kBunny), 1.0);
  const auto points = random_points(bunny->bounds(), 100000);
  omp_set_num_threads(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    long inside = 0;
#pragma omp parallel for reduction(+ : inside) schedule(dynamic, 256)
    for (int i = 0; i < static_cast<int>(points.size()); ++i) inside += bunny->contains(points[i]);
    benchmark::DoNotOptimize(inside);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(points.size()));
}
BENCHMARK(BM_BunnyContains)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same points through the bare hierarchical winding number (no grid shortcut), and points
// within about 5 mm of the surface, where the grid cannot answer.
void BM_BunnyWindingNumber(benchmark::State& state) {
  const pba::TriangleMesh mesh = pba::load_mesh(kBunny);
  const pba::WindingNumber winding(mesh);
  const auto bunny = pba::make_mesh_solid(mesh, 1.0);
  std::vector<Eigen::Vector3d> points = random_points(bunny->bounds(), 100000);
  if (state.range(1) == 1) {
    std::mt19937_64 rng(2);
    std::normal_distribution<double> n(0.0, 0.005);
    for (std::size_t i = 0; i < points.size(); ++i)
      points[i] = mesh.vertices[i % mesh.vertices.size()] + Eigen::Vector3d(n(rng), n(rng), n(rng));
  }
  omp_set_num_threads(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    long inside = 0;
#pragma omp parallel for reduction(+ : inside) schedule(dynamic, 256)
    for (int i = 0; i < static_cast<int>(points.size()); ++i) {
      inside += state.range(2) == 1 ? bunny->contains(points[i]) : winding(points[i]) > 0.5;
    }
    benchmark::DoNotOptimize(inside);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(points.size()));
}
// Args: threads, near-surface points?, through MeshSolid::contains (grid + winding)?
BENCHMARK(BM_BunnyWindingNumber)
    ->Args({1, 0, 0})
    ->Args({2, 0, 0})
    ->Args({1, 1, 0})
    ->Args({1, 1, 1})
    ->Args({2, 1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_BunnyBuild(benchmark::State& state) {
  const pba::TriangleMesh mesh = pba::load_mesh(kBunny);
  for (auto _ : state) benchmark::DoNotOptimize(pba::make_mesh_solid(mesh, 1.0));
}
BENCHMARK(BM_BunnyBuild)->Unit(benchmark::kMillisecond);

void BM_BunnySampleVolume(benchmark::State& state) {
  const auto bunny = pba::make_mesh_solid(pba::load_mesh(kBunny), 1.0);
  const double spacing = 1.0 / static_cast<double>(state.range(0));
  omp_set_num_threads(2);
  std::size_t n = 0;
  for (auto _ : state) n = pba::sample_volume(*bunny, spacing).position.size();
  state.counters["phyxels"] = static_cast<double>(n);
}
BENCHMARK(BM_BunnySampleVolume)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_BunnySampleSurface(benchmark::State& state) {
  const auto bunny = pba::make_mesh_solid(pba::load_mesh(kBunny), 1.0);
  const double spacing = 1.0 / static_cast<double>(state.range(0));
  std::size_t n = 0;
  for (auto _ : state) n = bunny->sample_surface(spacing, 1).size();
  state.counters["surfels"] = static_cast<double>(n);
}
BENCHMARK(BM_BunnySampleSurface)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond);

void BM_SphereSampleSurface(benchmark::State& state) {
  const auto sphere = pba::make_sphere(0.5);
  std::size_t n = 0;
  for (auto _ : state) n = sphere->sample_surface(0.01, 1).size();
  state.counters["surfels"] = static_cast<double>(n);
}
BENCHMARK(BM_SphereSampleSurface)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
