// Golden images: small jobs in tests/golden/ render through the whole pipeline (render_job) and
// every frame is compared with its reference in tests/golden/expected/<job>/ at the golden
// tolerance of docs/testing.md. PBA_UPDATE_GOLDENS=1 writes the references instead.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "e2e_util.h"
#include "job/job_parser.h"
#include "pipeline/run_job.h"
#include "video/image_compare.h"
#include "video/png_io.h"

namespace pba {
namespace {

using e2e::TempDir;
namespace fs = std::filesystem;

// The golden tolerance (docs/testing.md; the defaults of `pba compare`).
constexpr int kThreshold = 2;           // |delta| <= 2/255 ...
constexpr double kMaxFraction = 0.001;  // ... on >= 99.9% of pixels
constexpr int kMaxDiff = 16;            // max |delta| <= 16/255
constexpr double kMinPsnr = 40.0;       // PSNR >= 40 dB

bool update_goldens() {
  const char* v = std::getenv("PBA_UPDATE_GOLDENS");
  return v && std::string(v) == "1";
}

class Golden : public ::testing::TestWithParam<const char*> {};

TEST_P(Golden, FramesMatchReferences) {
  const std::string name = GetParam();
  const fs::path golden_dir = fs::path(e2e::source_dir()) / "tests" / "golden";
  const fs::path expected_dir = golden_dir / "expected" / name;
  TempDir tmp;
  const fs::path actual_dir = tmp.path() / "actual";

  const JobSpec job = load_job((golden_dir / (name + ".toml")).string());
  RenderOptions opt;
  opt.png_dir = actual_dir.string();
  opt.quiet = true;
  const RunStats stats = render_job(job, opt);
  ASSERT_EQ(stats.frames, static_cast<std::size_t>(job.frame_count()));
  ASSERT_GE(job.frame_count(), 3) << "a golden job should show a few frames";

  const std::vector<std::string> actual = e2e::list_dir(actual_dir);
  ASSERT_EQ(actual.size(), static_cast<std::size_t>(job.frame_count())) << e2e::join(actual);

  if (update_goldens()) {
    fs::remove_all(expected_dir);
    fs::create_directories(expected_dir);
    for (const std::string& f : actual) fs::copy_file(actual_dir / f, expected_dir / f);
    std::cerr << "[ golden ] PBA_UPDATE_GOLDENS=1: wrote " << actual.size() << " references to "
              << expected_dir << "\n";
    return;
  }

  ASSERT_TRUE(fs::is_directory(expected_dir))
      << "no references in " << expected_dir << "; run with PBA_UPDATE_GOLDENS=1 to create them";
  // The same set of frames: nothing missing, nothing extra.
  ASSERT_EQ(e2e::join(e2e::list_dir(expected_dir)), e2e::join(actual));

  for (const std::string& f : actual) {
    const Image a = read_png((actual_dir / f).string());
    const Image e = read_png((expected_dir / f).string());
    ASSERT_EQ(a.width, job.render.width);
    ASSERT_EQ(a.height, job.render.height);
    const ImageDiff d = compare_images(e, a, kThreshold);
    const bool ok =
        d.max_abs_diff <= kMaxDiff && d.fraction_over <= kMaxFraction && d.psnr_db >= kMinPsnr;
    if (!ok) {
      const std::string diff_path = (tmp.path() / ("diff_" + f)).string();
      write_png(diff_path, d.diff);
      ADD_FAILURE() << name << "/" << f << " outside the golden tolerance: max |delta| "
                    << d.max_abs_diff << " (<= " << kMaxDiff << "), fraction over " << kThreshold
                    << ": " << d.fraction_over << " (<= " << kMaxFraction << "), PSNR " << d.psnr_db
                    << " dB (>= " << kMinPsnr << ")\n  expected: " << (expected_dir / f).string()
                    << "\n  actual:   " << (actual_dir / f).string()
                    << "\n  diff:     " << diff_path
                    << "\n  (if the change is intended: PBA_UPDATE_GOLDENS=1, see docs/testing.md)";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(E2E, Golden,
                         ::testing::Values("sphere_drop", "cantilever", "phyxels_strain"),
                         [](const auto& p) { return std::string(p.param); });

}  // namespace
}  // namespace pba
