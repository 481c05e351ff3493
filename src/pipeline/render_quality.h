// Picture quality of pba's splats against a reference (docs/render-quality.md): a job's
// objects rendered by the splat renderer as `pba render` draws them, and the same scene drawn
// exactly (a mesh object's triangles, a box's faces, an analytic sphere) with the same shading
// at 16 samples per pixel through the same renderer. Colliders' surfaces are left out of both.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "job/job_spec.h"
#include "render/splat_frame.h"
#include "render/splat_probe.h"
#include "util/image.h"
#include "video/image_quality.h"

namespace pba {

class Simulator;

// Speckle: more than this many luma levels (of 255) darker than the 5×5 median.
constexpr float kSpeckleThreshold = 40.0f;

// A speckle pixel (image coordinates, rows top-down) and the splats that cover it.
struct PixelProbe {
  int x = 0, y = 0;
  float luma = 0, reference_luma = 0;  // 0..255; the reference's only where there is one
  std::vector<ProbedSplat> splats;
};

struct QualityReport {
  // Frame 0 of a job whose objects all have one (sphere, box, mesh), or a later frame of a job
  // of elastic meshes (the mesh moved by the surfels' displacement field).
  bool has_reference = false;
  double psnr_db = 0, ssim = 0;  // splats against the reference, over `box`
  double inside_psnr_db = 0;     // the same over the inside pixels only (no outline)
  // Silhouette error: pixels where exactly one of the two images shows an object, per pixel of
  // the reference's outline (about the mean distance between the outlines, in pixels).
  double silhouette_px = 0;
  int splat_only_pixels = 0, reference_only_pixels = 0;  // the two kinds of those pixels
  // PSNR over the pixels within 2 px of an edge of the reference (its outline and the steps in
  // shading between a box's faces), and how many they are.
  double edge_psnr_db = 0;
  int edge_pixels = 0;
  int speckles = 0;                      // inside the object (its mask eroded by 2 px)
  int reference_speckles = 0;            // the same count on the reference (a real thin dark
                                         // line, e.g. a shadowed seam, counts in both)
  int inside_pixels = 0;                 // the pixels where speckles are counted
  PixelBox box;                          // the objects' bounding box in the image, plus 8 px
  Image splats, reference, speckle_map;  // speckle_map: the splat image, speckles in red
  // The reference with the pixels only the splats show in red, only the reference in blue.
  Image outline_map;
  // With `probe`: every speckle pixel, and the lights' travel directions (the scene's).
  std::vector<PixelProbe> probes;
  std::vector<glm::vec3> light_directions;
};

// The exact scene of the job's objects at rest; InputError for a shape without one (cylinder,
// torus, capsule). With `deformed`, the simulation of the job at a later frame: each mesh's
// vertices moved by the displacement field its surfels follow (a fair reference for a
// deformed frame of elastic meshes).
SplatFrame reference_frame(const JobSpec& job, const Simulator* deformed = nullptr);

// Simulates the job to output frame `frame` (0 = the rest state) and measures its splat image
// against the reference when there is one (QualityReport::has_reference), else only the
// speckles (the mask from the splats). `samples` overrides the job's [render] samples when > 0.
// `clip` = false draws the splats without their clip lines (the sharp edges' before,
// docs/render-quality.md). `edge_aa` overrides the job's [render] edge_antialiasing for the
// splats when set (RenderSettings::edge_antialiasing; the reference and the masks never use it).
// A non-empty `state_file` keeps the simulator's state at `frame` there: read when its header
// names the same frame and physics keys, else simulated and written (the bench's shortcut for
// re-rendering a late frame; delete it when the simulator's code changes). `probe` fills
// QualityReport::probes.
QualityReport measure_quality(const JobSpec& job, int frame, int samples = 0, bool clip = true,
                              std::optional<bool> edge_aa = std::nullopt,
                              const std::string& state_file = "", bool probe = false);

}  // namespace pba
