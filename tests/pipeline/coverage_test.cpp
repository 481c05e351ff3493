// Coverage: a sphere rendered through the whole pipeline (sampling, surfels, splats) from several
// camera angles has no background pixel inside its silhouette. The silhouette is computed
// analytically from the camera and the sphere at frame 0 (rest state: gravity off, no motion)
// and shrunk by 2 px; the background is a colour the lit sphere never takes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>
#include <sstream>
#include <string>

#include "e2e_util.h"
#include "job/job_parser.h"
#include "pipeline/run_job.h"
#include "video/png_io.h"

namespace pba {
namespace {

using e2e::TempDir;

struct CameraCase {
  const char* name;
  glm::vec3 position, target, up;
  float fov;
};
void PrintTo(const CameraCase& c, std::ostream* os) {
  *os << c.name;
}

const glm::vec3 kCenter(0.05f, 0.3f, -0.02f);
constexpr float kRadius = 0.1f;
constexpr int kWidth = 160, kHeight = 120;

std::string sphere_job(const CameraCase& c) {
  auto v = [](glm::vec3 p) {
    std::ostringstream o;
    o << "[" << p.x << ", " << p.y << ", " << p.z << "]";
    return o.str();
  };
  std::ostringstream o;
  o << "[simulation]\nduration = 0.0333\ngravity = [0.0, 0.0, 0.0]\n"
    << "[[object]]\nshape = \"sphere\"\nsize = [" << kRadius << "]\nposition = " << v(kCenter)
    << "\nphyxel_spacing = 0.025\nneighbors = 12\ncolor = [0.8, 0.25, 0.2]\n"
    << "[object.material]\nyoung = 5.0e4\ndamping = 0.0\n"
    << "[camera]\nposition = " << v(c.position) << "\ntarget = " << v(c.target)
    << "\nup = " << v(c.up) << "\nfov = " << c.fov << "\n"
    << "[render]\nwidth = " << kWidth << "\nheight = " << kHeight
    << "\nfps = 30\nbackground = [0.0, 1.0, 0.0]\nground = false\nshadows = false\n";
  return o.str();
}

// The viewing ray through image point (px, py) (pixel units, y down), as glm::perspective and
// glm::lookAt set up the camera.
glm::vec3 ray(const CameraCase& c, double px, double py) {
  const glm::vec3 f = glm::normalize(c.target - c.position);
  const glm::vec3 r = glm::normalize(glm::cross(f, glm::normalize(c.up)));
  const glm::vec3 u = glm::cross(r, f);
  const float ty = std::tan(glm::radians(c.fov) / 2), tx = ty * kWidth / kHeight;
  const float nx = static_cast<float>(2 * px / kWidth - 1);
  const float ny = static_cast<float>(1 - 2 * py / kHeight);
  return glm::normalize(f + nx * tx * r + ny * ty * u);
}

// Whether the ray through (px, py) hits the sphere: angle to the centre below asin(R / d).
bool hits_sphere(const CameraCase& c, double px, double py) {
  const glm::vec3 to_c = kCenter - c.position;
  const float d = glm::length(to_c);
  const float cos_angle = glm::dot(ray(c, px, py), to_c / d);
  return cos_angle > std::cos(std::asin(kRadius / d));
}

// Inside the silhouette shrunk by `margin` px: the pixel centre and a ring of radius `margin`
// around it all hit the sphere (the silhouette is a convex conic).
bool inside_shrunk(const CameraCase& c, int x, int y, double margin) {
  const double cx = x + 0.5, cy = y + 0.5;
  if (!hits_sphere(c, cx, cy)) return false;
  for (int k = 0; k < 16; ++k) {
    const double a = 2 * M_PI * k / 16;
    if (!hits_sphere(c, cx + margin * std::cos(a), cy + margin * std::sin(a))) return false;
  }
  return true;
}

bool is_background(const Image& im, int x, int y) {
  const auto* p = im.pixel(x, y);
  return p[0] <= 8 && p[1] >= 247 && p[2] <= 8;  // (0, 255, 0) up to rounding
}

// Frame 0 of the job `text`, rendered through the whole pipeline into `tmp`.
Image render_first_frame(const TempDir& tmp, const std::string& text) {
  const std::string path = tmp.file("sphere.toml");
  e2e::write_text(path, text);
  RenderOptions opt;
  opt.png_dir = tmp.file("png");
  opt.first_frame = 0;
  opt.last_frame = 1;
  opt.quiet = true;
  render_job(load_job(path), opt);
  return read_png(tmp.file("png/frame_00000.png"));
}

class Coverage : public ::testing::TestWithParam<CameraCase> {};

TEST_P(Coverage, NoBackgroundInsideSilhouette) {
  const CameraCase& c = GetParam();
  TempDir tmp;
  const Image im = render_first_frame(tmp, sphere_job(c));
  ASSERT_EQ(im.width, kWidth);
  ASSERT_EQ(im.height, kHeight);

  int inside = 0, holes = 0, stray = 0;
  std::ostringstream first_holes;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      if (inside_shrunk(c, x, y, 2.0)) {
        ++inside;
        if (is_background(im, x, y)) {
          if (holes++ < 10) first_holes << " (" << x << "," << y << ")";
        }
      } else if (!hits_sphere(c, x + 0.5, y + 0.5) && !is_background(im, x, y)) {
        // Outside the silhouette: only the splats' overhang near the rim may cover pixels.
        bool near = false;
        for (int k = 0; k < 16 && !near; ++k) {
          const double a = 2 * M_PI * k / 16;
          near = hits_sphere(c, x + 0.5 + 6 * std::cos(a), y + 0.5 + 6 * std::sin(a));
        }
        stray += !near;
      }
    }
  EXPECT_GT(inside, 300) << "the silhouette should cover a fair part of the image";
  EXPECT_EQ(holes, 0) << holes << " background pixels inside the silhouette of " << inside
                      << " (first:" << first_holes.str() << "); frame kept in " << tmp.path();
  // And the sphere is where the camera says: nothing drawn more than 6 px outside it.
  EXPECT_EQ(stray, 0) << "pixels drawn far outside the analytic silhouette";
}

// [render] edge_antialiasing reaches the frame and acts at the outline only: with it, many
// pixels within a pixel of the analytic silhouette change, none deep inside the sphere (its
// quality against the reference: RenderQuality.EdgeAntialiasingSmoothsTheOutline).
TEST(EdgeAntialiasing, TheJobKeyChangesTheOutlineOnly) {
  const CameraCase c{"front", {0.05f, 0.3f, 0.6f}, kCenter, {0, 1, 0}, 40};
  const auto frame = [&](bool on) {
    TempDir tmp;
    return render_first_frame(
        tmp, sphere_job(c) + "edge_antialiasing = " + (on ? "true" : "false") + "\n");
  };
  const Image hard = frame(false), smooth = frame(true);
  // Largest channel difference of a pixel between the two frames.
  const auto difference = [&](int x, int y) {
    int d = 0;
    for (int k = 0; k < 3; ++k)
      d = std::max(d, std::abs(hard.pixel(x, y)[k] - smooth.pixel(x, y)[k]));
    return d;
  };
  int outline = 0, blended = 0, inside_worst = 0;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      const bool centre = hits_sphere(c, x + 0.5, y + 0.5);
      bool edge = false;  // the silhouette passes within a pixel
      for (int k = 0; k < 8 && !edge; ++k)
        edge = hits_sphere(c, x + 0.5 + std::cos(k * M_PI / 4), y + 0.5 + std::sin(k * M_PI / 4)) !=
               centre;
      outline += edge;
      blended += edge && difference(x, y) > 16;
      if (inside_shrunk(c, x, y, 3.0)) inside_worst = std::max(inside_worst, difference(x, y));
    }
  // Measured: 153 of 328 outline pixels blended; inside at most 4 levels (the normals' weights
  // move a little where splats overlap).
  EXPECT_GT(blended, 2 * outline / 5) << "of " << outline << " outline pixels";
  EXPECT_LE(inside_worst, 4);
}

INSTANTIATE_TEST_SUITE_P(
    E2E, Coverage,
    ::testing::Values(
        CameraCase{"front", {0.05f, 0.3f, 0.6f}, kCenter, {0, 1, 0}, 40},
        CameraCase{"side_oblique", {0.6f, 0.45f, 0.1f}, {0.0f, 0.28f, 0.0f}, {0, 1, 0}, 35},
        CameraCase{"top_down", {0.05f, 0.9f, -0.02f}, kCenter, {0, 0, -1}, 30},
        CameraCase{"from_below_rolled", {-0.3f, 0.0f, -0.4f}, kCenter, {1, 1, 0}, 45},
        CameraCase{"close_wide", {0.05f, 0.3f, 0.3f}, {0.1f, 0.32f, -0.02f}, {0, 1, 0}, 70}),
    [](const auto& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace pba
