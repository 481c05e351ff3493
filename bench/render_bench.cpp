// Three-pass EWA frame at 1280×720 for 100k/200k/500k splats on a bumpy sphere (about 2×
// overlap), with ground and shadow map. Reports ms per frame and per pass (glFinish after
// each pass when per_pass = 1; frame_ms without it is the real frame time). llvmpipe's
// thread count is LP_NUM_THREADS from the environment (4 when unset: osmesa_context.cpp);
// PBA_SHADER_DIR=DIR loads the shaders from DIR (to time variants per pass).
//
// `render_bench --frames N SPLATS SHADOWS` instead renders N frames of one case after the
// warm-up and prints the process CPU time per frame: run it under
// `perf stat -e instructions` with N = 0 and N = 20 and the difference is the instructions
// of 20 frames, which the load of other processes does not change. A fifth argument PNG
// writes the last frame there (to compare images before and after a renderer change).
//
// `render_bench --job JOB.toml N FRAME [SHADOWS [PNG]]` renders a real job's frame instead:
// the job is simulated to output frame FRAME (0 = the rest pose, no simulation), its splat
// frame built as `pba render` builds it, and rendered N times with the job's renderer
// settings and camera (SHADOWS 0/1 overrides the job's shadows). Prints the splat count, the
// process CPU per frame and, from one more pass of N frames with glFinish after each pass,
// the wall time per pass. PBA_SHADER_DIR=DIR loads the shaders from DIR (to time variants),
// PBA_SHADOW_MAP_SIZE=N overrides the shadow map's size. PBA_SAMPLES=1|4|16 sets the
// supersampling and PBA_SHADER_DIR the shaders of either form (docs/render-quality.md);
// PBA_EDGE_AA=0|1 turns the shading pass's edge anti-aliasing off or on (default: on; in
// --job the job's [render] edge_antialiasing). Last, the share of the
// pixels each shading variant drew (render/shading_regions.h).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <glm/glm.hpp>
#include <string>

#include "job/job_parser.h"
#include "pipeline/frame_builder.h"
#include "pipeline/scene_builder.h"
#include "render/splat_renderer.h"
#include "sim/simulator.h"
#include "video/png_io.h"

namespace {

pba::SplatFrame bumpy_sphere(int n) {
  pba::SplatFrame f;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  const float radius = 1.0f;
  const float r = std::sqrt(2.0f * 4.0f * radius * radius / static_cast<float>(n));
  for (int i = 0; i < n; ++i) {
    const double y = 1.0 - 2.0 * (i + 0.5) / n;
    const double ring = std::sqrt(1.0 - y * y);
    const double phi = golden * i;
    const glm::vec3 nrm(static_cast<float>(std::cos(phi) * ring), static_cast<float>(y),
                        static_cast<float>(std::sin(phi) * ring));
    const float bump = 1.0f + 0.05f * std::sin(7 * nrm.x) * std::sin(5 * nrm.y + 3 * nrm.z);
    const glm::vec3 helper = std::abs(nrm.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    const glm::vec3 t = glm::normalize(glm::cross(helper, nrm));
    f.centers.push_back(glm::vec3(0, 1.1f, 0) + radius * bump * nrm);
    f.axis_u.push_back(t * r);
    f.axis_v.push_back(glm::cross(nrm, t) * r);
    f.colors.push_back(glm::vec3(0.5f + 0.4f * nrm.x, 0.5f + 0.4f * nrm.y, 0.6f));
  }
  return f;
}

pba::Camera bench_camera() {
  pba::Camera camera;
  camera.position = {0, 1.6f, 3.6f};
  camera.target = {0, 1.0f, 0};
  return camera;
}

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

int fixed_frames(int frames, int splats, bool shadows, const char* png) {
  pba::RenderSettings settings;
  settings.shadows = shadows;
  if (const char* samples = std::getenv("PBA_SAMPLES")) settings.samples = std::atoi(samples);
  if (const char* dir = std::getenv("PBA_SHADER_DIR")) settings.shader_dir = dir;  // experiments
  if (const char* aa = std::getenv("PBA_EDGE_AA")) settings.edge_antialiasing = std::atoi(aa) != 0;
  pba::SplatRenderer renderer(settings);
  const pba::SplatFrame frame = bumpy_sphere(splats);
  const pba::Camera camera = bench_camera();
  pba::Image image = renderer.render(frame, camera);  // warm-up: shader JIT, buffers
  const double c0 = process_cpu_seconds();
  double wall = 0;
  for (int k = 0; k < frames; ++k) {
    image = renderer.render(frame, camera);
    wall += renderer.last_pass_ms().total;
  }
  const double cpu = process_cpu_seconds() - c0;
  std::printf("%d frames of %d splats, shadows %d: %.1f ms wall, %.1f ms process CPU per frame\n",
              frames, splats, shadows ? 1 : 0, frames ? wall / frames : 0.0,
              frames ? 1e3 * cpu / frames : 0.0);
  const pba::ShadedPixels& px = renderer.last_shaded_pixels();
  std::printf(
      "shading pass, %% of the pixels: splats %.1f, edge anti-aliased %.1f\n",
      100.0 * static_cast<double>(px.shadowed + px.lit) / (settings.width * settings.height),
      100.0 * static_cast<double>(px.outline) / (settings.width * settings.height));
  if (png) pba::write_png(png, image);
  return 0;
}

int job_frames(const char* job_path, int frames, int frame_index, int shadows, const char* png) {
  const pba::JobSpec job = pba::load_job(job_path);
  const pba::Scene scene = pba::build_scene(job);
  pba::Simulator sim(scene.sim);
  pba::FrameBuilder builder(sim, scene.surfels, scene.static_surfels, job.render,
                            pba::object_colors(job), scene.multi_surface);
  if (frame_index > 0) sim.advance_to(static_cast<double>(frame_index) / job.render.fps);
  const pba::SplatFrame frame = builder.build(sim, sim.deformation_gradients());
  pba::RenderSettings settings = scene.render;
  if (shadows >= 0) settings.shadows = shadows != 0;
  if (const char* dir = std::getenv("PBA_SHADER_DIR")) settings.shader_dir = dir;  // experiments
  if (const char* samples = std::getenv("PBA_SAMPLES")) settings.samples = std::atoi(samples);
  if (const char* size = std::getenv("PBA_SHADOW_MAP_SIZE"))
    settings.shadow_map_size = std::atoi(size);
  if (const char* aa = std::getenv("PBA_EDGE_AA")) settings.edge_antialiasing = std::atoi(aa) != 0;
  pba::Image image;
  {
    pba::SplatRenderer renderer(settings);
    image = renderer.render(frame, scene.camera);  // warm-up: shader JIT, buffers
    const double c0 = process_cpu_seconds();
    double wall = 0;
    for (int k = 0; k < frames; ++k) {
      image = renderer.render(frame, scene.camera);
      wall += renderer.last_pass_ms().total;
    }
    const double cpu = process_cpu_seconds() - c0;
    std::printf(
        "%s frame %d: %zu splats, %dx%d, shadows %d, %zu lights: %.1f ms wall, %.1f ms "
        "process CPU per frame (%d frames)\n",
        job_path, frame_index, frame.centers.size(), settings.width, settings.height,
        settings.shadows ? 1 : 0, settings.lights.size(), frames ? wall / frames : 0.0,
        frames ? 1e3 * cpu / frames : 0.0, frames);
  }
  settings.time_passes = true;
  pba::SplatRenderer timed(settings);
  timed.render(frame, scene.camera);
  pba::PassTimes sum;
  for (int k = 0; k < frames; ++k) {
    timed.render(frame, scene.camera);
    const pba::PassTimes& t = timed.last_pass_ms();
    sum.upload += t.upload, sum.shadow += t.shadow, sum.visibility += t.visibility;
    sum.attribute += t.attribute, sum.shade += t.shade, sum.readback += t.readback;
  }
  const double k = frames ? 1.0 / frames : 0.0;
  std::printf(
      "per pass (wall, glFinish after each): upload %.1f, shadow %.1f, visibility %.1f, "
      "attribute %.1f, shade %.1f, readback %.1f ms\n",
      sum.upload * k, sum.shadow * k, sum.visibility * k, sum.attribute * k, sum.shade * k,
      sum.readback * k);
  const pba::ShadedPixels& px = timed.last_shaded_pixels();
  const double all = 0.01 * settings.width * settings.height;
  std::printf(
      "shading pass, %% of the pixels: splats %.1f (with shadows %.1f, edge anti-aliased %.1f), "
      "ground with shadows %.1f, ground %.1f, inner ground %.1f, background %.1f\n",
      (px.shadowed + px.lit) / all, px.shadowed / all, px.outline / all, px.ground_shadowed / all,
      px.ground / all, px.inner_ground / all, px.background / all);
  if (png) pba::write_png(png, image);
  return 0;
}

void BM_SplatFrame(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  pba::RenderSettings settings;  // 1280×720, ground, shadows, default key light
  settings.shadows = state.range(1) != 0;
  settings.time_passes = state.range(2) != 0;
  if (const char* dir = std::getenv("PBA_SHADER_DIR")) settings.shader_dir = dir;  // experiments
  pba::SplatRenderer renderer(settings);
  const pba::SplatFrame frame = bumpy_sphere(n);
  const pba::Camera camera = bench_camera();
  renderer.render(frame, camera);  // warm-up: shader JIT, buffer allocation

  pba::PassTimes sum;
  for (auto _ : state) {
    const pba::Image image = renderer.render(frame, camera);
    benchmark::DoNotOptimize(image.rgba.data());
    const pba::PassTimes& t = renderer.last_pass_ms();
    state.SetIterationTime(t.total / 1000.0);
    sum.upload += t.upload;
    sum.shadow += t.shadow;
    sum.visibility += t.visibility;
    sum.attribute += t.attribute;
    sum.shade += t.shade;
    sum.readback += t.readback;
    sum.total += t.total;
  }
  const double k = 1.0 / static_cast<double>(state.iterations());
  state.counters["frame_ms"] = sum.total * k;
  state.counters["upload_ms"] = sum.upload * k;
  state.counters["shadow_ms"] = sum.shadow * k;
  state.counters["visibility_ms"] = sum.visibility * k;
  state.counters["attribute_ms"] = sum.attribute * k;
  state.counters["shade_ms"] = sum.shade * k;
  state.counters["readback_ms"] = sum.readback * k;
  const char* threads = std::getenv("LP_NUM_THREADS");
  state.SetLabel(std::string("LP_NUM_THREADS=") + (threads ? threads : "(unset)"));
}

BENCHMARK(BM_SplatFrame)
    ->ArgNames({"splats", "shadows", "per_pass"})
    ->Args({100000, 1, 0})
    ->Args({100000, 1, 1})
    ->Args({200000, 1, 0})
    ->Args({200000, 1, 1})
    ->Args({200000, 0, 0})
    ->Args({200000, 0, 1})
    ->Args({500000, 1, 0})
    ->Args({500000, 1, 1})
    ->UseManualTime()
    ->MeasureProcessCPUTime()  // CPU column: all llvmpipe threads, robust to other load
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0);

}  // namespace

int main(int argc, char** argv) {
  if ((argc == 5 || argc == 6) && std::string(argv[1]) == "--frames")
    return fixed_frames(std::atoi(argv[2]), std::atoi(argv[3]), std::atoi(argv[4]) != 0,
                        argc == 6 ? argv[5] : nullptr);
  if (argc >= 5 && argc <= 7 && std::string(argv[1]) == "--job")
    return job_frames(argv[2], std::atoi(argv[3]), std::atoi(argv[4]),
                      argc >= 6 ? std::atoi(argv[5]) : -1, argc == 7 ? argv[6] : nullptr);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
