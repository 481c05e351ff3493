#include "pipeline/figure.h"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "pipeline/bitmap_font.h"
#include "pipeline/frame_builder.h"
#include "util/interrupt.h"
#include "pipeline/progress.h"
#include "pipeline/scene_builder.h"
#include "render/splat_renderer.h"
#include "sim/watchdog.h"
#include "util/error.h"
#include "video/atomic_file.h"
#include "video/png_io.h"

namespace pba {

namespace {

std::vector<std::string> split_commas(const std::string& list, const std::string& option) {
  std::vector<std::string> items;
  std::stringstream s(list);
  std::string item;
  while (std::getline(s, item, ',')) items.push_back(item);
  if (items.empty() || list.back() == ',')
    throw InputError(option + ": expected a comma-separated list, got '" + list + "'");
  return items;
}

double srgb_to_linear(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}
double linear_to_srgb(double c) {
  c = std::clamp(c, 0.0, 1.0);
  return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055;
}
std::uint8_t to_byte(double srgb) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(srgb, 0.0, 1.0) * 255));
}

// Fewest decimals (1..4) that print every time exactly, so labels of one figure agree.
int label_decimals(const std::vector<double>& times) {
  for (int d = 1; d < 4; ++d) {
    const double f = std::pow(10.0, d);
    bool exact = true;
    for (double t : times) exact &= std::abs(std::round(t * f) / f - t) < 1e-9;
    if (exact) return d;
  }
  return 4;
}

void blit(const Image& src, Image& dst, int x0, int y0) {
  for (int y = 0; y < src.height; ++y)
    std::copy_n(src.pixel(0, y), 4 * src.width, dst.pixel(x0, y0 + y));
}

// The times of the figure, checked against the job.
std::vector<double> figure_times(const JobSpec& job, const FigureOptions& o) {
  if (o.times.empty() == o.frames.empty())
    throw InputError("figure: give exactly one of --at (times) and --frames");
  std::vector<double> t;
  const int last_frame = job.frame_count() - 1;
  for (int f : o.frames) {
    if (f < 0 || f > last_frame)
      throw InputError("--frames: expected frame numbers in [0, " + std::to_string(last_frame) +
                       "], got " + std::to_string(f));
    t.push_back(static_cast<double>(f) / job.render.fps);
  }
  const double end = static_cast<double>(last_frame) / job.render.fps;
  for (double x : o.times) {
    if (!std::isfinite(x) || x < 0 || x > end + 1e-9) {
      std::ostringstream m;
      m << "--at: expected times in [0, " << end << "] s (the job's duration), got " << x;
      throw InputError(m.str());
    }
    // A time on the frame grid becomes that frame's time exactly (0.1 * 30 != 3 in binary).
    const double k = std::round(x * job.render.fps);
    t.push_back(std::abs(x * job.render.fps - k) < 1e-6 ? k / job.render.fps : x);
  }
  if (!std::is_sorted(t.begin(), t.end()))
    throw InputError(std::string(o.frames.empty() ? "--at" : "--frames") +
                     ": expected ascending values");
  return t;
}

}  // namespace

std::vector<double> parse_time_list(const std::string& list, const std::string& option) {
  std::vector<double> v;
  for (const std::string& s : split_commas(list, option)) {
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || s.find_first_not_of(" \t", used) != std::string::npos || !std::isfinite(x))
      throw InputError(option + ": expected a time in seconds, got '" + s + "'");
    v.push_back(x);
  }
  return v;
}

std::vector<int> parse_frame_list(const std::string& list, const std::string& option) {
  std::vector<int> v;
  for (const std::string& s : split_commas(list, option)) {
    std::size_t used = 0;
    int x = 0;
    try {
      x = std::stoi(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || s.find_first_not_of(" \t", used) != std::string::npos)
      throw InputError(option + ": expected a frame number, got '" + s + "'");
    v.push_back(x);
  }
  return v;
}

FigureLayout figure_layout(const JobSpec& job, const FigureOptions& o) {
  if (!(o.scale > 0) || !std::isfinite(o.scale))
    throw InputError("--scale: expected a factor > 0, got " + std::to_string(o.scale));
  if (o.panel_width < 0)
    throw InputError("--width: expected a panel width in px > 0, got " +
                     std::to_string(o.panel_width));
  if (o.gap < -1) throw InputError("--gap: expected px >= 0, got " + std::to_string(o.gap));
  FigureLayout l;
  const double aspect = static_cast<double>(job.render.height) / job.render.width;
  l.panel_width =
      o.panel_width > 0 ? o.panel_width : static_cast<int>(std::lround(job.render.width * o.scale));
  l.panel_height = o.panel_width > 0 ? static_cast<int>(std::lround(o.panel_width * aspect))
                                     : static_cast<int>(std::lround(job.render.height * o.scale));
  if (l.panel_width < 16 || l.panel_height < 16 || l.panel_width > 8192 || l.panel_height > 8192)
    throw InputError("figure: panels of " + std::to_string(l.panel_width) + " x " +
                     std::to_string(l.panel_height) +
                     " px are outside [16, 8192]; change --width or --scale");
  l.gap = o.gap >= 0 ? o.gap : static_cast<int>(std::lround(0.02 * l.panel_width));
  if (o.labels) {
    const int s = std::max(1, static_cast<int>(std::lround(l.panel_height / 110.0)));
    l.caption_height = text_height(s) + 2 * 2 * s;
  }
  return l;
}

Image alpha_from_white_black(const Image& w, const Image& b) {
  if (w.width != b.width || w.height != b.height)
    throw InternalError("alpha_from_white_black: image sizes differ");
  std::array<double, 256> lin;
  for (int i = 0; i < 256; ++i) lin[i] = srgb_to_linear(i / 255.0);
  Image out(w.width, w.height);
  for (std::size_t p = 0; p < out.rgba.size(); p += 4) {
    const std::uint8_t *pw = &w.rgba[p], *pb = &b.rgba[p];
    std::uint8_t* o = &out.rgba[p];
    if (std::equal(pw, pw + 3, pb)) {  // opaque: keep the bytes exactly
      std::copy_n(pw, 3, o);
      o[3] = 255;
      continue;
    }
    // Over white: a c + (1 - a); over black: a c. Their difference is 1 - a in every channel.
    double diff = 0;
    for (int k = 0; k < 3; ++k) diff += lin[pw[k]] - lin[pb[k]];
    const double a = std::clamp(1 - diff / 3, 0.0, 1.0);
    const std::uint8_t a8 = to_byte(a);
    o[3] = a8;
    for (int k = 0; k < 3; ++k) o[k] = a8 == 0 ? 0 : to_byte(linear_to_srgb(lin[pb[k]] / a));
  }
  return out;
}

Image render_figure(const JobSpec& job, const FigureOptions& o) {
  const std::vector<double> times = figure_times(job, o);
  const FigureLayout l = figure_layout(job, o);
  if (o.sim_threads > 0) omp_set_num_threads(o.sim_threads);

  const Scene scene = build_scene(job);
  RenderSettings rs = scene.render;
  rs.width = l.panel_width;
  rs.height = l.panel_height;
  const bool transparent = o.background == FigureBackground::Transparent;
  if (o.background != FigureBackground::Job) rs.background = glm::vec3(1);
  SplatRenderer renderer(rs);
  std::unique_ptr<SplatRenderer> over_black;  // second pass that recovers alpha
  if (transparent) {
    RenderSettings black = rs;
    black.background = glm::vec3(0);
    over_black = std::make_unique<SplatRenderer>(black);
  }

  // Canvas: background colour (or clear), panels on top, captions below.
  const int n = static_cast<int>(times.size());
  Image canvas(n * l.panel_width + (n - 1) * l.gap, l.panel_height + l.caption_height);
  std::array<std::uint8_t, 4> paper = {0, 0, 0, 0};
  if (!transparent)
    paper = {to_byte(linear_to_srgb(rs.background.r)), to_byte(linear_to_srgb(rs.background.g)),
             to_byte(linear_to_srgb(rs.background.b)), 255};
  for (std::size_t p = 0; p < canvas.rgba.size(); p += 4)
    std::copy(paper.begin(), paper.end(), &canvas.rgba[p]);
  TextStyle ink;
  ink.scale = std::max(1, static_cast<int>(std::lround(l.panel_height / 110.0)));
  const bool dark =
      !transparent &&
      0.2126 * rs.background.r + 0.7152 * rs.background.g + 0.0722 * rs.background.b < 0.2;
  std::fill_n(ink.rgba, 3, dark ? 255 : 0);

  // The simulation follows exactly the frame sequence of `pba render` (same substeps), so a
  // panel at a frame time is that frame; a time between frames is one extra advance_to.
  Simulator sim(scene.sim);
  FrameBuilder builder(sim, scene.surfels, scene.static_surfels, job.render, object_colors(job),
                       scene.multi_surface);
  // The multi surface carries state from frame to frame: build every frame, as render does.
  const bool every_frame = std::find(scene.multi_surface.begin(), scene.multi_surface.end(), 1) !=
                           scene.multi_surface.end();
  Watchdog watchdog(sim);
  Progress progress("figure", n, !o.quiet);
  const int decimals = label_decimals(times);
  int frame = 0;
  for (int k = 0; k < n; ++k) {
    const double t = times[k];
    const int whole = static_cast<int>(std::floor(t * job.render.fps + 1e-9));
    for (; frame <= whole; ++frame) {
      if (int sig = interrupt_signal()) throw Interrupted(sig);
      const double tf = static_cast<double>(frame) / job.render.fps;
      if (tf < sim.time()) continue;  // an earlier panel went past this frame time already
      sim.advance_to(tf);
      const std::vector<Mat3> gradients = sim.deformation_gradients();
      watchdog.check(sim, frame, gradients);
      if (every_frame && sim.time() < t) builder.build(sim, gradients);
    }
    sim.advance_to(t);
    const SplatFrame splats = builder.build(sim, sim.deformation_gradients());
    const Image panel = transparent
                            ? alpha_from_white_black(renderer.render(splats, scene.camera),
                                                     over_black->render(splats, scene.camera))
                            : renderer.render(splats, scene.camera);
    blit(panel, canvas, l.panel_x(k), 0);
    if (o.labels) {
      char text[32];
      std::snprintf(text, sizeof text, "t = %.*f s", decimals, t);
      const int x = l.panel_x(k) + (l.panel_width - text_width(text, ink.scale)) / 2;
      draw_text(canvas, x, l.panel_height + 2 * ink.scale, text, ink);
    }
    progress.update(k + 1, t);
  }
  progress.finish();
  return canvas;
}

void write_figure(const JobSpec& job, const FigureOptions& o) {
  if (o.output.empty()) throw InputError("figure: no output file: pass -o FILE.png");
  check_output_directory(o.output);
  write_png(o.output, render_figure(job, o));
}

}  // namespace pba
