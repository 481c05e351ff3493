// `pba figure`: panels are exactly the frames `pba render` writes, laid out side by side with
// captions; the transparent background is alpha 0 wherever no object (or ground) is seen.
#include "pipeline/figure.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "e2e_util.h"
#include "job/job_parser.h"
#include "pipeline/run_job.h"
#include "util/error.h"
#include "video/png_io.h"

namespace pba {
namespace {

using e2e::TempDir;
namespace fs = std::filesystem;

JobSpec sphere_drop() {
  return load_job((fs::path(e2e::source_dir()) / "tests" / "golden" / "sphere_drop.toml").string());
}

// Panel k of `fig` (at the layout's position) against the image `frame`: largest channel
// difference, alpha included.
int panel_max_diff(const Image& fig, const FigureLayout& l, int k, const Image& frame) {
  EXPECT_EQ(frame.width, l.panel_width);
  EXPECT_EQ(frame.height, l.panel_height);
  int worst = 0;
  for (int y = 0; y < l.panel_height; ++y)
    for (int x = 0; x < l.panel_width; ++x)
      for (int c = 0; c < 4; ++c)
        worst = std::max(worst, std::abs(fig.pixel(l.panel_x(k) + x, y)[c] - frame.pixel(x, y)[c]));
  return worst;
}

TEST(Figure, PanelsAreTheRenderedFramesSideBySide) {
  const JobSpec job = sphere_drop();
  TempDir tmp;
  RenderOptions ro;
  ro.png_dir = tmp.file("frames");
  ro.quiet = true;
  ro.last_frame = 3;  // frames 0, 1, 2
  render_job(job, ro);

  FigureOptions fo;
  fo.frames = {0, 2};
  fo.quiet = true;
  const FigureLayout l = figure_layout(job, fo);
  const Image fig = render_figure(job, fo);
  ASSERT_EQ(l.panel_width, job.render.width);
  ASSERT_EQ(l.panel_height, job.render.height);
  EXPECT_EQ(fig.width, 2 * l.panel_width + l.gap);
  EXPECT_EQ(fig.height, l.panel_height + l.caption_height);
  EXPECT_GT(l.caption_height, 0);
  for (int k = 0; k < 2; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", fo.frames[k]);
    const Image frame = read_png((fs::path(ro.png_dir) / name).string());
    // Same simulation substeps, same renderer and settings: the same bytes.
    EXPECT_EQ(panel_max_diff(fig, l, k, frame), 0) << "panel " << k;
  }
  // Panels differ (the ball falls), and the caption strip has ink in it.
  EXPECT_GT(
      panel_max_diff(fig, l, 0, read_png((fs::path(ro.png_dir) / "frame_00002.png").string())), 0);
  int ink = 0;
  for (int y = l.panel_height; y < fig.height; ++y)
    for (int x = 0; x < l.panel_width; ++x) ink += fig.pixel(x, y)[0] < 128;
  EXPECT_GT(ink, 20);
}

TEST(Figure, TimesOnTheFrameGridGiveTheFramesAndSizesFollowTheOptions) {
  const JobSpec job = sphere_drop();
  FigureOptions by_frame, by_time;
  by_frame.frames = {0, 3};
  by_time.times = {0.0, 0.1};  // 0.1 s * 30 fps = frame 3
  by_frame.quiet = by_time.quiet = true;
  by_frame.labels = by_time.labels = false;
  const Image a = render_figure(job, by_frame), b = render_figure(job, by_time);
  EXPECT_EQ(a.rgba, b.rgba);
  EXPECT_EQ(a.height, job.render.height);  // no caption

  FigureOptions wide;
  wide.times = {0.05};
  wide.panel_width = 240;
  wide.gap = 0;
  const FigureLayout l = figure_layout(job, wide);
  EXPECT_EQ(l.panel_width, 240);
  EXPECT_EQ(l.panel_height, 180);  // the job's 4:3
  wide.scale = 0.5;
  wide.panel_width = 0;
  EXPECT_EQ(figure_layout(job, wide).panel_width, 80);
}

TEST(Figure, TransparentBackgroundIsClearWhereNoObjectIs) {
  JobSpec job = sphere_drop();
  job.render.shadows = false;  // the job's ground stays on: a transparent figure leaves it out
  JobSpec no_ground = job;
  no_ground.render.ground = false;
  TempDir tmp;
  RenderOptions ro;
  ro.png_dir = tmp.file("frames");
  ro.quiet = true;
  ro.first_frame = 1;
  ro.last_frame = 2;
  render_job(no_ground, ro);
  const Image frame = read_png(tmp.file("frames/frame_00001.png"));

  FigureOptions fo;
  fo.frames = {1};
  fo.background = FigureBackground::Transparent;
  fo.quiet = true;
  const FigureLayout l = figure_layout(job, fo);
  const Image fig = render_figure(job, fo);
  const std::uint8_t* bg = frame.pixel(0, 0);  // a corner shows the job's background
  int clear = 0, opaque = 0;
  for (int y = 0; y < l.panel_height; ++y)
    for (int x = 0; x < l.panel_width; ++x) {
      const bool background = std::memcmp(frame.pixel(x, y), bg, 3) == 0;
      const std::uint8_t alpha = fig.pixel(x, y)[3];
      if (background) {
        EXPECT_EQ(alpha, 0) << "at " << x << "," << y;
        clear += alpha == 0;
      } else {
        opaque += alpha == 255;
      }
    }
  EXPECT_GT(clear, l.panel_width * l.panel_height / 2);
  EXPECT_GT(opaque, 100);  // the ball
  // The caption strip of a transparent figure is clear too, apart from the ink.
  EXPECT_EQ(fig.pixel(fig.width - 1, fig.height - 1)[3], 0);
}

TEST(Figure, OnlyPngSvgAndPdfOutputIsWritten) {
  FigureOptions fo;
  fo.frames = {0};
  fo.quiet = true;
  TempDir tmp;
  for (const char* name : {"x.jpg", "x.eps", "x", "x.png.tmp"}) {
    fo.output = tmp.file(name);
    EXPECT_THROW(write_figure(sphere_drop(), fo), InputError) << name;
    EXPECT_FALSE(std::filesystem::exists(fo.output)) << name;
  }
  fo.output = tmp.file("x.PNG");
  write_figure(sphere_drop(), fo);
  EXPECT_TRUE(std::filesystem::exists(fo.output));
}

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// SVG and PDF pages: the size is px · 72/dpi pt, the panels are embedded images and the
// captions glyph outlines (vector).
TEST(Figure, VectorFiguresHaveThePrintSizeImagesAndVectorCaptions) {
  const JobSpec job = sphere_drop();
  FigureOptions fo;
  fo.frames = {0, 2};
  fo.quiet = true;
  fo.dpi = 144;  // half a point per pixel
  const FigureLayout l = figure_layout(job, fo);
  const int width = 2 * l.panel_width + l.gap, height = l.panel_height + l.caption_height;
  TempDir tmp;
  fo.output = tmp.file("f.svg");
  write_figure(job, fo);
  const std::string svg = file_text(fo.output);
  char size[96];
  std::snprintf(size, sizeof size, "width=\"%gpt\" height=\"%gpt\"", width / 2.0, height / 2.0);
  EXPECT_NE(svg.find(size), std::string::npos) << size;
  std::size_t images = 0;
  for (std::size_t p = svg.find("<image"); p != std::string::npos; p = svg.find("<image", p + 1))
    ++images;
  EXPECT_EQ(images, 2u);                              // one per panel
  EXPECT_NE(svg.find("<symbol"), std::string::npos);  // the caption glyphs, as outlines
  EXPECT_EQ(svg.find("<text"), std::string::npos);

  fo.output = tmp.file("f.pdf");
  fo.labels = false;
  write_figure(job, fo);
  const std::string pdf = file_text(fo.output);
  EXPECT_EQ(pdf.rfind("%PDF-", 0), 0u);
  const FigureLayout unlabelled = figure_layout(job, fo);
  std::snprintf(size, sizeof size, "/MediaBox [ 0 0 %g %g ]", width / 2.0,
                unlabelled.panel_height / 2.0);
  EXPECT_NE(pdf.find(size), std::string::npos) << size;
  EXPECT_NE(pdf.find("/Subtype /Image"), std::string::npos);
  EXPECT_EQ(pdf.find("/Font"), std::string::npos);  // no labels: no caption font
}

// With SOURCE_DATE_EPOCH the PDF carries that date, so the same figure is the same bytes; without
// it cairo stamps the time of writing and two runs a second apart differ.
TEST(Figure, PdfWithSourceDateEpochIsReproducible) {
  const JobSpec job = sphere_drop();
  FigureOptions fo;
  fo.frames = {0};
  fo.quiet = true;
  TempDir tmp;
  ::setenv("SOURCE_DATE_EPOCH", "1766016000", 1);  // 2025-12-18 00:00:00 UTC
  std::vector<std::string> pdfs;
  for (const char* name : {"a.pdf", "b.pdf"}) {
    fo.output = tmp.file(name);
    write_figure(job, fo);
    pdfs.push_back(file_text(fo.output));
  }
  ::setenv("SOURCE_DATE_EPOCH", "yesterday", 1);
  fo.output = tmp.file("c.pdf");
  EXPECT_THROW(write_figure(job, fo), InputError);
  ::unsetenv("SOURCE_DATE_EPOCH");
  EXPECT_EQ(pdfs[0], pdfs[1]);
  EXPECT_NE(pdfs[0].find("/CreationDate (20251218000000"), std::string::npos);
}

TEST(Figure, UnCompositingRecoversAlphaAndColour) {
  Image w(3, 1), b(3, 1);
  const std::uint8_t white[4] = {255, 255, 255, 255}, black[4] = {0, 0, 0, 255},
                     red[4] = {200, 30, 10, 255};
  std::memcpy(w.pixel(0, 0), white, 4), std::memcpy(b.pixel(0, 0), black, 4);  // background
  std::memcpy(w.pixel(1, 0), red, 4), std::memcpy(b.pixel(1, 0), red, 4);      // opaque
  // Half-covered mid grey 0.5 (linear): 0.75 over white, 0.25 over black (linear).
  const std::uint8_t w_half[4] = {225, 225, 225, 255}, b_half[4] = {137, 137, 137, 255};
  std::memcpy(w.pixel(2, 0), w_half, 4), std::memcpy(b.pixel(2, 0), b_half, 4);
  const Image a = alpha_from_white_black(w, b);
  EXPECT_EQ(a.pixel(0, 0)[3], 0);
  EXPECT_EQ(a.pixel(1, 0)[3], 255);
  EXPECT_EQ(a.pixel(1, 0)[0], 200);
  EXPECT_NEAR(a.pixel(2, 0)[3], 128, 2);
  EXPECT_NEAR(a.pixel(2, 0)[0], 188, 3);  // sRGB of linear 0.5
}

TEST(Figure, BadTimesAreInputErrors) {
  const JobSpec job = sphere_drop();
  EXPECT_THROW(parse_time_list("0,abc", "--at"), InputError);
  EXPECT_THROW(parse_time_list("0,", "--at"), InputError);
  EXPECT_THROW(parse_time_list("1.0s", "--at"), InputError);
  EXPECT_EQ(parse_time_list("0, 0.5,1e-1", "--at"), (std::vector<double>{0, 0.5, 0.1}));
  FigureOptions o;
  o.quiet = true;
  o.times = {0.0, 5.0};  // the job lasts 0.1333 s
  EXPECT_THROW(render_figure(job, o), InputError);
  o.times = {0.1, 0.0};
  EXPECT_THROW(render_figure(job, o), InputError);
  o.times = {};
  o.frames = {0, 99};
  EXPECT_THROW(render_figure(job, o), InputError);
  o.frames = {};
  EXPECT_THROW(render_figure(job, o), InputError);  // neither list
  o.frames = {0};
  o.panel_width = -5;
  EXPECT_THROW(render_figure(job, o), InputError);
  o.panel_width = 8;  // a panel smaller than 16 px
  EXPECT_THROW(render_figure(job, o), InputError);
  o.panel_width = 0;
  o.scale = 0;
  EXPECT_THROW(render_figure(job, o), InputError);
}

TEST(Figure, CommandLineWritesThePngAndRejectsBadValuesWithExitCode2) {
  TempDir tmp;
  const std::string job = e2e::source_dir() + "/tests/golden/sphere_drop.toml";
  const auto ok =
      e2e::run_pba({"figure", job, "--frames", "0,1", "--background", "white", "--threads", "1",
                    "-o", tmp.file("f.png"), "--quiet", "--dpi", "300"},
                   tmp.path());
  ASSERT_EQ(ok.exit_code, 0) << e2e::describe(ok);
  const Image f = read_png(tmp.file("f.png"));
  EXPECT_EQ(f.pixel(0, 0)[0], 255);  // white background instead of the job's blue
  // 300 dpi is 11811 pixels per metre in the pHYs chunk (big-endian x, y, unit 1 = metre).
  std::ifstream in(tmp.file("f.png"), std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string phys = std::string("pHYs") + std::string("\0\0\x2e\x23\0\0\x2e\x23\x01", 9);
  EXPECT_NE(bytes.find(phys), std::string::npos);
  for (const std::vector<std::string>& bad : {std::vector<std::string>{"--at", "0,x"},
                                              {"--at", "0,9"},
                                              {"--background", "pink"},
                                              {"--dpi", "-3"}}) {
    std::vector<std::string> args = {"figure", job, "-o", tmp.file("g.png"), "--quiet"};
    if (bad[0] == "--background" || bad[0] == "--dpi") args.insert(args.end(), {"--at", "0"});
    args.insert(args.end(), bad.begin(), bad.end());
    const auto r = e2e::run_pba(args, tmp.path());
    EXPECT_EQ(r.exit_code, 2) << e2e::describe(r);
    EXPECT_NE(r.err.find("error"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(tmp.file("g.png")));
  }
}

}  // namespace
}  // namespace pba
