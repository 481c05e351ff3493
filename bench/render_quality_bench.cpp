// Picture quality of job frames (docs/render-quality.md, pipeline/render_quality.h): prints a
// Markdown table with, per case, PSNR and SSIM of the splats against the reference, the
// silhouette error and the speckle count. Usage:
//   render_quality_bench [--samples N] [--no-clip] [--[no-]edge-aa] [--breakdown]
//                        [--probe] [--state DIR] [--out DIR [--zoom X,Y,W,H,K]] JOB[@FRAME]...
// FRAME (default 0) is the output frame the job is simulated to. --samples overrides the
// jobs' [render] samples. --no-clip draws the splats without their clip lines (sharp edges).
// --edge-aa / --no-edge-aa draw them with or without the shading pass's edge anti-aliasing
// (default: the job's [render] edge_antialiasing, on unless the job says otherwise).
// --state DIR keeps the simulator's state at each later frame in DIR/<job>_<frame>.state and
// reads it on the next run instead of simulating (delete DIR when the simulator changes).
// --probe lists, per case, every speckle pixel (in the crops' coordinates) and the splats that
// cover it: blended, hidden behind the front surface or clipped there, with their eye depth,
// |(s, t)|, weight, edge anti-aliasing reach, view cosine, radius, the cosine of their normal
// with each light and whether they carry clip lines (render/splat_probe.h).
// --breakdown adds, per case, the share of the squared error inside and in the edge band, and
// the outline pixels on the splats only and on the reference only.
// --out writes, per case, crops of the objects' box:
// DIR/<job>_<frame>_[noclip_][edgeaa_|hard_]{splats,reference,speckles,diff}.png (speckles in red;
// diff: the reference dimmed, pixels more than 8/255 off in red), and with --breakdown
// ..._outline.png: the reference, the pixels only the splats cover in red, only it in blue. --zoom
// adds DIR/<job>_<frame>_zoom.png: the pixels [X, X+W) × [Y, Y+H) of the crops enlarged K times
// (nearest pixel), splats, reference (where there is one) and speckles side by side.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "job/job_parser.h"
#include "pipeline/render_quality.h"
#include "util/error.h"
#include "video/image_compare.h"
#include "video/png_io.h"

namespace {

pba::Image crop(const pba::Image& image, const pba::PixelBox& b) {
  pba::Image out(b.x1 - b.x0, b.y1 - b.y0);
  for (int y = b.y0; y < b.y1; ++y)
    std::copy_n(image.pixel(b.x0, y), 4 * out.width, out.pixel(0, y - b.y0));
  return out;
}

// Crops of `images` at `b`, each pixel a K×K block, side by side with a 2 px white gap.
pba::Image zoom(const std::vector<const pba::Image*>& images, const pba::PixelBox& b, int k) {
  const int w = (b.x1 - b.x0) * k, h = (b.y1 - b.y0) * k, gap = 2;
  const int n = static_cast<int>(images.size());
  pba::Image out(n * w + (n - 1) * gap, h);
  std::fill(out.rgba.begin(), out.rgba.end(), 255);
  for (int i = 0; i < n; ++i)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        std::copy_n(images[i]->pixel(b.x0 + x / k, b.y0 + y / k), 4,
                    out.pixel(i * (w + gap) + x, y));
  return out;
}

void print_probes(const pba::QualityReport& q) {
  static const char* const kRole[] = {"blended", "hidden ", "clipped"};
  for (const pba::PixelProbe& p : q.probes) {
    std::printf("  speckle at crop (%d, %d): luma %.0f", p.x - q.box.x0, p.y - q.box.y0, p.luma);
    if (q.has_reference) std::printf(", reference %.0f", p.reference_luma);
    std::printf("\n");
    for (const pba::ProbedSplat& s : p.splats) {
      std::printf("    splat %zu %s z %.4f |st| %.2f w %.2f reach %.2f cos(view) %.2f r %.4f",
                  s.index, kRole[static_cast<int>(s.role)], s.eye_depth, s.r, s.weight, s.reach,
                  s.view_cosine, s.radius);
      std::printf(" cos(lights)");
      for (const glm::vec3& d : q.light_directions)
        std::printf(" %.2f", glm::dot(s.normal, -glm::normalize(d)));
      std::printf("%s\n", s.has_clip_lines ? " clip lines" : "");
    }
  }
}

int run(int argc, char** argv) {
  int samples = 0;
  bool clip = true, breakdown = false, probe = false;
  std::optional<bool> edge_aa;  // the job's [render] edge_antialiasing unless given
  std::string out, state_dir;
  pba::PixelBox zoom_box;
  int zoom_k = 0;
  std::vector<std::string> cases;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--samples" && i + 1 < argc) {
      samples = std::atoi(argv[++i]);
    } else if (a == "--edge-aa" || a == "--no-edge-aa") {
      edge_aa = a == "--edge-aa";
    } else if (a == "--breakdown") {
      breakdown = true;
    } else if (a == "--probe") {
      probe = true;
    } else if (a == "--no-clip") {
      clip = false;
    } else if (a == "--state" && i + 1 < argc) {
      state_dir = argv[++i];
    } else if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else if (a == "--zoom" && i + 1 < argc) {
      int w = 0, h = 0;
      if (std::sscanf(argv[++i], "%d,%d,%d,%d,%d", &zoom_box.x0, &zoom_box.y0, &w, &h, &zoom_k) !=
              5 ||
          w <= 0 || h <= 0 || zoom_k <= 0) {
        std::fprintf(stderr, "render_quality_bench: --zoom X,Y,W,H,K (W, H, K > 0)\n");
        return 2;
      }
      zoom_box.x1 = zoom_box.x0 + w;
      zoom_box.y1 = zoom_box.y0 + h;
    } else {
      cases.push_back(a);
    }
  }
  if (cases.empty()) {
    std::fprintf(stderr,
                 "usage: render_quality_bench [--samples N] [--no-clip] [--[no-]edge-aa] "
                 "[--breakdown] [--probe] [--state DIR] [--out DIR [--zoom X,Y,W,H,K]] "
                 "JOB[@FRAME]...\n");
    return 2;
  }
  if (!out.empty()) std::filesystem::create_directories(out);
  if (!state_dir.empty()) std::filesystem::create_directories(state_dir);
  std::printf(
      "| job | frame | size | samples | clip | PSNR (dB) | PSNR inside (dB) | PSNR at edges (dB) | "
      "SSIM | silhouette (px) | speckles (reference) / inside pixels |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& c : cases) {
    const auto at = c.find('@');
    const std::string path = c.substr(0, at);
    const int frame = at == std::string::npos ? 0 : std::atoi(c.substr(at + 1).c_str());
    const pba::JobSpec job = pba::load_job(path);
    const std::string name = std::filesystem::path(path).stem().string();
    const std::string state = state_dir.empty() || frame == 0
                                  ? ""
                                  : state_dir + "/" + name + "_" + std::to_string(frame) + ".state";
    const pba::QualityReport q =
        pba::measure_quality(job, frame, samples, clip, edge_aa, state, probe);
    const int n = samples > 0 ? samples : job.render.samples;
    const std::string drawn = std::string(clip ? "yes" : "no") +
                              (edge_aa.value_or(job.render.edge_antialiasing) ? ", edge AA" : "");
    if (q.has_reference)
      std::printf(
          "| %s | %d | %dx%d | %d | %s | %.1f | %.1f | %.1f | %.4f | %.2f | %d (%d) / %d |\n",
          name.c_str(), frame, q.splats.width, q.splats.height, n, drawn.c_str(), q.psnr_db,
          q.inside_psnr_db, q.edge_psnr_db, q.ssim, q.silhouette_px, q.speckles,
          q.reference_speckles, q.inside_pixels);
    else
      std::printf("| %s | %d | %dx%d | %d | %s | – | – | – | – | – | %d / %d |\n", name.c_str(),
                  frame, q.splats.width, q.splats.height, n, drawn.c_str(), q.speckles,
                  q.inside_pixels);
    if (breakdown && q.has_reference) {
      // Squared error per region, from each region's PSNR and pixel count.
      const auto sse = [](double db, double pixels) { return pixels * std::pow(10.0, -db / 10); };
      const double box = sse(q.psnr_db, q.box.area());
      std::printf(
          "  box %d px; inside %d px %.0f %% of the squared error; edge band %d px %.0f %%\n",
          q.box.area(), q.inside_pixels, 100 * sse(q.inside_psnr_db, q.inside_pixels) / box,
          q.edge_pixels, 100 * sse(q.edge_psnr_db, q.edge_pixels) / box);
      std::printf("  outline: %d pixels on the splats only, %d on the reference only\n",
                  q.splat_only_pixels, q.reference_only_pixels);
    }
    print_probes(q);
    std::fflush(stdout);
    if (out.empty()) continue;
    const std::string stem = out + "/" + name + "_" + std::to_string(frame) + "_" +
                             (clip ? "" : "noclip_") +
                             (!edge_aa   ? ""
                              : *edge_aa ? "edgeaa_"
                                         : "hard_");
    pba::write_png(stem + "splats.png", crop(q.splats, q.box));
    pba::write_png(stem + "speckles.png", crop(q.speckle_map, q.box));
    if (zoom_k > 0) {
      const pba::PixelBox z{q.box.x0 + zoom_box.x0, q.box.y0 + zoom_box.y0, q.box.x0 + zoom_box.x1,
                            q.box.y0 + zoom_box.y1};
      if (zoom_box.x0 < 0 || zoom_box.y0 < 0 || z.x1 > q.box.x1 || z.y1 > q.box.y1) {
        std::fprintf(stderr, "render_quality_bench: --zoom box outside the %dx%d crop\n",
                     q.box.x1 - q.box.x0, q.box.y1 - q.box.y0);
        return 2;
      }
      std::vector<const pba::Image*> panels{&q.splats};
      if (q.has_reference) panels.push_back(&q.reference);
      panels.push_back(&q.speckle_map);
      pba::write_png(stem + "zoom.png", zoom(panels, z, zoom_k));
    }
    if (!q.has_reference) continue;
    if (!edge_aa) pba::write_png(stem + "reference.png", crop(q.reference, q.box));  // the same
    if (breakdown) pba::write_png(stem + "outline.png", crop(q.outline_map, q.box));
    pba::write_png(stem + "diff.png",
                   crop(pba::compare_images(q.splats, q.reference, 8).diff, q.box));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const pba::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
