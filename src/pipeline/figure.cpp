#include "pipeline/figure.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "pipeline/caption_font.h"
#include "pipeline/frame_builder.h"
#include "pipeline/progress.h"
#include "pipeline/scene_builder.h"
#include "pipeline/sim_cache.h"
#include "render/splat_renderer.h"
#include "sim/watchdog.h"
#include "util/error.h"
#include "util/interrupt.h"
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

// Captions of 9 pt at a print resolution, else about a twelfth of the panel height; at least
// 9 px.
TextStyle caption_style(int panel_height, int dpi) {
  TextStyle style;
  const double px = dpi > 0 ? 9.0 / 72.0 * dpi : panel_height / 12.0;
  style.pixel_size = std::max(9, static_cast<int>(std::lround(px)));
  return style;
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

std::string format_time(double t) {
  std::ostringstream s;
  s << t;
  return s.str();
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
    const TextStyle style = caption_style(l.panel_height, o.dpi);
    l.caption_height = text_height(style) + style.pixel_size / 2;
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

  // From a cache: only the view is built (no sampling, no simulation).
  std::optional<CacheReader> cache;
  if (!o.from_cache.empty()) cache.emplace(o.from_cache, job);
  const auto cached_frame = [&](double t) {
    const double k = std::round(t * job.render.fps);
    if (std::abs(t * job.render.fps - k) > 1e-6)
      throw InputError("--at " + format_time(t) +
                       ": not a frame time, and --from-cache holds frames only (use --frames, "
                       "or times on the 1/fps grid)");
    return static_cast<int>(k);
  };
  for (double t : times)  // every panel's frame before anything is rendered
    if (cache) cache->verify(cached_frame(t));
  Scene scene;
  if (cache)
    set_render_view(job, cache->ground_y(), scene.render, scene.camera);
  else
    scene = build_scene(job);
  RenderSettings rs = scene.render;
  rs.width = l.panel_width;
  rs.height = l.panel_height;
  const bool transparent = o.background == FigureBackground::Transparent;
  if (o.background != FigureBackground::Job) rs.background = glm::vec3(1);
  if (transparent) rs.ground = false;  // nothing but the objects: the page shows through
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
  TextStyle ink = caption_style(l.panel_height, o.dpi);
  const bool dark =
      !transparent &&
      0.2126 * rs.background.r + 0.7152 * rs.background.g + 0.0722 * rs.background.b < 0.2;
  std::fill_n(ink.rgba, 3, dark ? 255 : 0);

  // The simulation follows exactly the frame sequence of `pba render` (same substeps), so a
  // panel at a frame time is that frame; a time between frames is one extra advance_to.
  // (Nothing is simulated from a cache: it holds frame times only.)
  std::optional<Simulator> sim;
  std::optional<FrameBuilder> builder;
  std::optional<Watchdog> watchdog;
  if (!cache) {
    sim.emplace(scene.sim);
    builder.emplace(*sim, scene.surfels, scene.static_surfels, job.render, object_colors(job),
                    scene.multi_surface);
    watchdog.emplace(*sim);
  }
  // The multi surface carries state from frame to frame: build every frame, as render does.
  const bool every_frame = std::find(scene.multi_surface.begin(), scene.multi_surface.end(), 1) !=
                           scene.multi_surface.end();
  Progress progress("figure", n, !o.quiet);
  const int decimals = label_decimals(times);
  int frame = 0;
  const auto splats_at = [&](double t) {
    if (cache) return cache->read(cached_frame(t)).splats;
    const int whole = static_cast<int>(std::floor(t * job.render.fps + 1e-9));
    for (; frame <= whole; ++frame) {
      if (int sig = interrupt_signal()) throw Interrupted(sig);
      const double tf = static_cast<double>(frame) / job.render.fps;
      if (tf < sim->time()) continue;  // an earlier panel went past this frame time already
      sim->advance_to(tf);
      const std::vector<Mat3> gradients = sim->deformation_gradients();
      watchdog->check(*sim, frame, gradients);
      if (every_frame && sim->time() < t) builder->build(*sim, gradients);
    }
    sim->advance_to(t);
    return builder->build(*sim, sim->deformation_gradients());
  };
  for (int k = 0; k < n; ++k) {
    const double t = times[k];
    const SplatFrame splats = splats_at(t);
    const Image panel = transparent
                            ? alpha_from_white_black(renderer.render(splats, scene.camera),
                                                     over_black->render(splats, scene.camera))
                            : renderer.render(splats, scene.camera);
    blit(panel, canvas, l.panel_x(k), 0);
    if (o.labels) {
      char text[32];
      std::snprintf(text, sizeof text, "t = %.*f s", decimals, t);
      const int x = l.panel_x(k) + (l.panel_width - text_width(text, ink)) / 2;
      draw_text(canvas, x, l.panel_height + ink.pixel_size / 4, text, ink);
    }
    progress.update(k + 1, t);
  }
  progress.finish();
  return canvas;
}

void write_figure(const JobSpec& job, const FigureOptions& o) {
  if (o.output.empty()) throw InputError("figure: no output file: pass -o FILE.png");
  std::string extension = std::filesystem::path(o.output).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (extension != ".png")
    throw InputError("figure: -o " + o.output + ": pba writes figures as PNG only (.png)");
  check_output_directory(o.output);
  if (o.dpi < 0 || o.dpi > 10000)
    throw InputError("--dpi: expected 1..10000, got " + std::to_string(o.dpi));
  write_png(o.output, render_figure(job, o), o.dpi);
}

}  // namespace pba
