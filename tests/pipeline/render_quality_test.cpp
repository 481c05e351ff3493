// Picture quality against the exact reference (docs/render-quality.md): the sphere and the
// close-up bunny at rest and a box (tests/quality/*.toml) within 35 dB of their reference inside
// the object and free of speckles. Over the whole box the outline dominates the error (the
// bunny's: its outline against the mesh's facets): those bounds only guard the measured values
// against getting worse.
#include <gtest/gtest.h>

#include <string>

#include "job/job_parser.h"
#include "pipeline/render_quality.h"
#include "tests/test_paths.h"

namespace pba {
namespace {

std::string quality_job(const std::string& name) {
  return std::string(PBA_SOURCE_DIR) + "/tests/quality/" + name + ".toml";
}

TEST(RenderQuality, SphereAtRestMatchesTheAnalyticSphere) {
  const QualityReport q = measure_quality(load_job(quality_job("sphere_rest")), 0);
  ASSERT_TRUE(q.has_reference);
  EXPECT_GT(q.inside_pixels, 30000);  // the sphere fills a good part of the 480×360 frame
  EXPECT_GE(q.inside_psnr_db, 35.0);  // 50.9 dB measured
  // 46.1 (41.8 without edge anti-aliasing, 37.1 tangent ellipses, 35.3 round splats)
  EXPECT_GE(q.psnr_db, 45.0);
  EXPECT_GE(q.ssim, 0.995);         // 0.9963 (0.9937 without edge anti-aliasing)
  EXPECT_LT(q.silhouette_px, 0.2);  // 0.04 (0.41 tangent ellipses, 0.59 round splats)
  EXPECT_EQ(q.speckles, 0);
}

TEST(RenderQuality, BunnyCloseUpAtRestMatchesTheMesh) {
  const QualityReport q = measure_quality(load_job(quality_job("bunny_closeup")), 0);
  ASSERT_TRUE(q.has_reference);
  EXPECT_GT(q.inside_pixels, 30000);
  EXPECT_GE(q.inside_psnr_db, 40.5);  // 41.6 dB measured (39.8 with the crease rule per point)
  // 35.2 with the default edge anti-aliasing (34.0 without it, 33.6 without the face clip
  // lines either, 33.1 with neither, 30.4 tangent ellipses, 27.0 round splats): the 35 dB
  // target
  EXPECT_GE(q.psnr_db, 35.0);
  EXPECT_GE(q.ssim, 0.980);          // 0.9817 (0.9793 without edge anti-aliasing)
  EXPECT_LT(q.silhouette_px, 0.34);  // 0.30 (0.35 before, 0.64 tangent ellipses, 1.40 round)
  EXPECT_EQ(q.speckles, 0);          // 94 before the shadow pass pushed the splats back
}

// A deformed frame's reference is the mesh moved by the surfels' displacement field: the
// close-up bunny, falling for one frame (about 5 mm, 4 px), still matches it, and the mesh at
// rest does not.
TEST(RenderQuality, DeformedFrameMatchesTheDisplacedMesh) {
  const JobSpec job = load_job(quality_job("bunny_closeup"));
  const QualityReport q = measure_quality(job, 1);
  ASSERT_TRUE(q.has_reference);
  EXPECT_GE(q.inside_psnr_db, 35.0);  // 41.3 dB measured (33.8 over the box)
  EXPECT_LT(q.silhouette_px, 0.45);   // 0.33
  EXPECT_EQ(q.speckles, 0);
  const QualityReport rest = measure_quality(job, 0);
  ASSERT_GT(psnr_db(q.splats, rest.reference, q.box), 0.0);
  EXPECT_LT(psnr_db(q.splats, rest.reference, q.box), q.psnr_db - 5.0);
}

// A box's edges: the splats near an edge carry the other face's plane as a clip line and end
// there; without the lines their discs stand out past the edge in round bumps.
TEST(RenderQuality, BoxAtRestKeepsItsEdgesSharp) {
  const JobSpec job = load_job(quality_job("box_rest"));
  const QualityReport q = measure_quality(job, 0);
  ASSERT_TRUE(q.has_reference);
  EXPECT_GT(q.edge_pixels, 2000);
  EXPECT_GE(q.inside_psnr_db, 35.0);  // 45.7 dB measured
  EXPECT_GE(q.psnr_db, 44.0);         // 45.7 (42.7 without edge anti-aliasing)
  EXPECT_GE(q.edge_psnr_db, 37.0);    // 38.5 (34.9)
  EXPECT_LT(q.silhouette_px, 0.5);    // 0.05
  EXPECT_LE(q.speckles, 2);           // 1
  const QualityReport unclipped = measure_quality(job, 0, 0, false);
  EXPECT_LT(unclipped.edge_psnr_db, 25.0);  // 22.2
  EXPECT_GT(unclipped.silhouette_px, 2.0);  // 3.80
}

// Edge anti-aliasing in the shading pass (on by default) blends the outline pixels by the
// splats' coverage: the sphere's outline comes close to the 16-sample reference's, the inside
// and the outline's position (the masks are drawn without it) stay as they are.
TEST(RenderQuality, EdgeAntialiasingSmoothsTheOutline) {
  const JobSpec job = load_job(quality_job("sphere_rest"));
  ASSERT_TRUE(job.render.edge_antialiasing);  // the default
  const QualityReport hard = measure_quality(job, 0, 0, true, false);
  const QualityReport smooth = measure_quality(job, 0);
  EXPECT_GT(smooth.edge_psnr_db, hard.edge_psnr_db + 4.0);  // 38.0 against 32.6 dB measured
  EXPECT_GT(smooth.psnr_db, hard.psnr_db + 3.0);            // 46.1 against 41.8
  EXPECT_NEAR(smooth.inside_psnr_db, hard.inside_psnr_db, 0.5);
  EXPECT_EQ(smooth.silhouette_px, hard.silhouette_px);
  EXPECT_EQ(smooth.speckles, 0);
}

// The reference is not the splat image again: with a coarse surfel spacing (big splats, a
// blotchy surface) the PSNR falls well below the target, so the test above can fail.
TEST(RenderQuality, CoarseSplatsFallBelowTheTarget) {
  JobSpec job = load_job(quality_job("sphere_rest"));
  job.objects[0].surfel_spacing = 0.03;
  const QualityReport q = measure_quality(job, 0);
  EXPECT_LT(q.inside_psnr_db, 35.0);
  EXPECT_LT(q.psnr_db, 34.0);       // 32.4 measured, against 40.5 above
  EXPECT_GT(q.silhouette_px, 0.4);  // 0.63, against 0.2 above
}

}  // namespace
}  // namespace pba
