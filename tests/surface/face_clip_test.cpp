// Clip lines from a solid's own faces (surface/surfels.h, add_face_clip_lines): a splat tilted
// out of a face's plane ends just past it, one below the plane or nearly in it keeps its whole
// ellipse, and a line already there in the same direction stays the only one.
#include <gtest/gtest.h>

#include <cmath>

#include "surface/surfels.h"

namespace pba {
namespace {

const ClipLines kNone{Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero()};

bool kept(const ClipLines& clip, double s, double t) {
  for (const Eigen::Vector3f& l : clip)
    if (l.x() * s + l.y() * t > l.z() + 1e-6) return false;
  return true;
}

// A splat of radius r at the origin, tilted by `tilt` about z out of the face y <= 0.
struct Tilted {
  Vec3 u, v;
};
Tilted tilted(double r, double tilt) {
  return {r * Vec3(std::cos(tilt), std::sin(tilt), 0), r * Vec3(0, 0, -1)};
}

TEST(FaceClip, SplatTiltedOutOfAFaceEndsJustPastIt) {
  const double r = 0.006;
  const Tilted s = tilted(r, 0.5);
  const FaceClip face;
  ClipLines clip = kNone;
  add_face_clip_lines(Vec3::Zero(), s.u, s.v, r, {{Vec3(0, 1, 0), 0.0}}, face, clip);
  ASSERT_FALSE(clip[0].head<2>().isZero() && clip[1].head<2>().isZero());
  int cut = 0;
  for (int i = -20; i <= 20; ++i)
    for (int j = -20; j <= 20; ++j) {
      const double a = i / 20.0, b = j / 20.0;
      if (a * a + b * b > 1) continue;
      const double y = (a * s.u + b * s.v).y();
      if (y > (face.offset + 1e-4) * r) {
        EXPECT_FALSE(kept(clip, a, b)) << a << " " << b;
        ++cut;
      }
      if (y < (face.offset - 1e-4) * r) {
        EXPECT_TRUE(kept(clip, a, b)) << a << " " << b;
      }
    }
  EXPECT_GT(cut, 100);  // the tilt lifts about a third of the ellipse past the offset
}

TEST(FaceClip, SplatUnderOrAlongTheFaceKeepsItsEllipse) {
  const double r = 0.006;
  const FaceClip face;
  for (const auto& [centre_y, tilt] : {std::pair{-0.5 * r, 0.4}, std::pair{0.0, 0.02}}) {
    const Tilted s = tilted(r, tilt);
    ClipLines clip = kNone;
    add_face_clip_lines(Vec3(0, centre_y, 0), s.u, s.v, r, {{Vec3(0, 1, 0), 0.0}}, face, clip);
    EXPECT_TRUE(clip[0].head<2>().isZero() && clip[1].head<2>().isZero()) << tilt;
  }
}

TEST(FaceClip, ALineThereInTheSameDirectionStaysAlone) {
  const double r = 0.006;
  const Tilted s = tilted(r, 0.5);
  const Eigen::Vector3f box_edge(static_cast<float>(0.5 * r), 0, static_cast<float>(0.4 * r));
  ClipLines clip{box_edge, Eigen::Vector3f::Zero()};
  add_face_clip_lines(Vec3::Zero(), s.u, s.v, r, {{Vec3(0, 1, 0), 0.0}}, FaceClip{}, clip);
  EXPECT_EQ(clip[0], box_edge);
  EXPECT_TRUE(clip[1].head<2>().isZero());
  // A face across the other axis fills the free slot.
  add_face_clip_lines(Vec3::Zero(), s.u, s.v, r, {{Vec3(0, 0, -1), -0.5 * r}}, FaceClip{}, clip);
  EXPECT_EQ(clip[0], box_edge);
  EXPECT_FALSE(clip[1].head<2>().isZero());
}

}  // namespace
}  // namespace pba
