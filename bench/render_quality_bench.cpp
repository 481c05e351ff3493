// Picture quality of job frames (docs/render-quality.md, pipeline/render_quality.h): prints a
// Markdown table with, per case, PSNR and SSIM of the splats against the reference, the
// silhouette error and the speckle count. Usage:
//   render_quality_bench [--samples N] [--no-clip] [--out DIR] JOB[@FRAME]...
// FRAME (default 0) is the output frame the job is simulated to. --samples overrides the
// jobs' [render] samples. --no-clip draws the splats without their clip lines (sharp edges).
// --out writes, per case, crops of the objects' box:
// DIR/<job>_<frame>_{splats,reference,speckles,diff}.png (speckles in red; diff: the
// reference dimmed, pixels more than 8/255 off in red).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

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

int run(int argc, char** argv) {
  int samples = 0;
  bool clip = true;
  std::string out;
  std::vector<std::string> cases;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--samples" && i + 1 < argc) {
      samples = std::atoi(argv[++i]);
    } else if (a == "--no-clip") {
      clip = false;
    } else if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else {
      cases.push_back(a);
    }
  }
  if (cases.empty()) {
    std::fprintf(
        stderr,
        "usage: render_quality_bench [--samples N] [--no-clip] [--out DIR] JOB[@FRAME]...\n");
    return 2;
  }
  if (!out.empty()) std::filesystem::create_directories(out);
  std::printf(
      "| job | frame | size | samples | clip | PSNR (dB) | PSNR inside (dB) | PSNR at edges (dB) | "
      "SSIM | silhouette (px) | speckles (reference) / inside pixels |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& c : cases) {
    const auto at = c.find('@');
    const std::string path = c.substr(0, at);
    const int frame = at == std::string::npos ? 0 : std::atoi(c.substr(at + 1).c_str());
    const pba::JobSpec job = pba::load_job(path);
    const pba::QualityReport q = pba::measure_quality(job, frame, samples, clip);
    const std::string name = std::filesystem::path(path).stem().string();
    const int n = samples > 0 ? samples : job.render.samples;
    if (q.has_reference)
      std::printf(
          "| %s | %d | %dx%d | %d | %s | %.1f | %.1f | %.1f | %.4f | %.2f | %d (%d) / %d |\n",
          name.c_str(), frame, q.splats.width, q.splats.height, n, clip ? "yes" : "no", q.psnr_db,
          q.inside_psnr_db, q.edge_psnr_db, q.ssim, q.silhouette_px, q.speckles,
          q.reference_speckles, q.inside_pixels);
    else
      std::printf("| %s | %d | %dx%d | %d | %s | – | – | – | – | – | %d / %d |\n", name.c_str(),
                  frame, q.splats.width, q.splats.height, n, clip ? "yes" : "no", q.speckles,
                  q.inside_pixels);
    std::fflush(stdout);
    if (out.empty()) continue;
    const std::string stem =
        out + "/" + name + "_" + std::to_string(frame) + "_" + (clip ? "" : "noclip_");
    pba::write_png(stem + "splats.png", crop(q.splats, q.box));
    pba::write_png(stem + "speckles.png", crop(q.speckle_map, q.box));
    if (!q.has_reference) continue;
    pba::write_png(stem + "reference.png", crop(q.reference, q.box));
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
