#include "pipeline/figure.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "pipeline/caption_font.h"
#include "pipeline/figure_vector.h"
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

namespace {

// Where the panels' splat frames come from: a simulation cache (only the view is built: no
// sampling, no simulation) or a simulation that follows exactly the frame sequence of
// `pba render` (same substeps), so a panel at a frame time is that frame; a time between
// frames is one extra advance_to. Times must come in ascending order.
class PanelSource {
 public:
  PanelSource(const JobSpec& job, const FigureOptions& o, const std::vector<double>& times)
      : job_(job) {
    if (!o.from_cache.empty()) cache_.emplace(o.from_cache, job);
    for (double t : times)  // every panel's frame before anything is rendered
      if (cache_) cache_->verify(cached_frame(t));
    if (cache_) {
      set_render_view(job, cache_->ground_y(), scene_.render, scene_.camera);
      return;
    }
    scene_ = build_scene(job);
    sim_.emplace(scene_.sim);
    builder_.emplace(*sim_, scene_.surfels, scene_.static_surfels, job.render, object_colors(job),
                     scene_.multi_surface);
    watchdog_.emplace(*sim_);
    // The multi surface carries state from frame to frame: build every frame, as render does.
    every_frame_ = std::find(scene_.multi_surface.begin(), scene_.multi_surface.end(), 1) !=
                   scene_.multi_surface.end();
  }

  const Scene& scene() const { return scene_; }

  SplatFrame splats_at(double t) {
    if (cache_) return cache_->read(cached_frame(t)).splats;
    const double fps = job_.render.fps;
    const int whole = static_cast<int>(std::floor(t * fps + 1e-9));
    for (; frame_ <= whole; ++frame_) {
      if (int sig = interrupt_signal()) throw Interrupted(sig);
      const double tf = static_cast<double>(frame_) / fps;
      if (tf < sim_->time()) continue;  // an earlier panel went past this frame time already
      sim_->advance_to(tf);
      const std::vector<Mat3> gradients = sim_->deformation_gradients();
      watchdog_->check(*sim_, frame_, gradients);
      if (every_frame_ && sim_->time() < t) builder_->build(*sim_, gradients);
    }
    sim_->advance_to(t);
    return builder_->build(*sim_, sim_->deformation_gradients());
  }

 private:
  // A cache holds frame times only.
  int cached_frame(double t) const {
    const double k = std::round(t * job_.render.fps);
    if (std::abs(t * job_.render.fps - k) > 1e-6)
      throw InputError("--at " + format_time(t) +
                       ": not a frame time, and --from-cache holds frames only (use --frames, "
                       "or times on the 1/fps grid)");
    return static_cast<int>(k);
  }

  const JobSpec& job_;
  Scene scene_;
  std::optional<CacheReader> cache_;
  std::optional<Simulator> sim_;
  std::optional<FrameBuilder> builder_;
  std::optional<Watchdog> watchdog_;
  bool every_frame_ = false;
  int frame_ = 0;
};

// The paper (background colour, or clear) and the caption ink that shows on it.
void set_paper_and_ink(const glm::vec3& background, bool transparent, FigureSheet& sheet) {
  sheet.paper = {0, 0, 0, 0};
  if (!transparent)
    sheet.paper = {to_byte(linear_to_srgb(background.r)), to_byte(linear_to_srgb(background.g)),
                   to_byte(linear_to_srgb(background.b)), 255};
  const bool dark =
      !transparent && 0.2126 * background.r + 0.7152 * background.g + 0.0722 * background.b < 0.2;
  std::fill_n(sheet.ink.rgba, 3, dark ? 255 : 0);
}

}  // namespace

FigureSheet render_figure_sheet(const JobSpec& job, const FigureOptions& o) {
  const std::vector<double> times = figure_times(job, o);
  FigureSheet sheet;
  sheet.layout = figure_layout(job, o);
  const FigureLayout& l = sheet.layout;
  PanelSource source(job, o, times);

  RenderSettings rs = source.scene().render;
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
  const int n = static_cast<int>(times.size());
  sheet.width = n * l.panel_width + (n - 1) * l.gap;
  sheet.height = l.panel_height + l.caption_height;
  sheet.ink = caption_style(l.panel_height, o.dpi);
  set_paper_and_ink(rs.background, transparent, sheet);

  const Camera& camera = source.scene().camera;
  Progress progress("figure", n, !o.quiet);
  const int decimals = label_decimals(times);
  for (int k = 0; k < n; ++k) {
    const double t = times[k];
    const SplatFrame splats = source.splats_at(t);
    sheet.panels.push_back(transparent ? alpha_from_white_black(renderer.render(splats, camera),
                                                                over_black->render(splats, camera))
                                       : renderer.render(splats, camera));
    if (o.labels) {
      char text[32];
      std::snprintf(text, sizeof text, "t = %.*f s", decimals, t);
      sheet.captions.push_back(text);
    }
    progress.update(k + 1, t);
  }
  progress.finish();
  return sheet;
}

Image compose_figure(const FigureSheet& sheet) {
  const FigureLayout& l = sheet.layout;
  Image canvas(sheet.width, sheet.height);
  for (std::size_t p = 0; p < canvas.rgba.size(); p += 4)
    std::copy(sheet.paper.begin(), sheet.paper.end(), &canvas.rgba[p]);
  for (std::size_t k = 0; k < sheet.panels.size(); ++k) {
    const int x0 = l.panel_x(static_cast<int>(k));
    blit(sheet.panels[k], canvas, x0, 0);
    if (k >= sheet.captions.size()) continue;
    const std::string& text = sheet.captions[k];
    const int x = x0 + (l.panel_width - text_width(text, sheet.ink)) / 2;
    draw_text(canvas, x, l.panel_height + sheet.ink.pixel_size / 4, text, sheet.ink);
  }
  return canvas;
}

Image render_figure(const JobSpec& job, const FigureOptions& o) {
  return compose_figure(render_figure_sheet(job, o));
}

FigureFormat figure_format(const std::string& output) {
  std::string extension = std::filesystem::path(output).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (extension == ".png") return FigureFormat::Png;
  if (extension == ".svg") return FigureFormat::Svg;
  if (extension == ".pdf") return FigureFormat::Pdf;
  throw InputError("figure: -o " + output +
                   ": pba writes figures as PNG, SVG or PDF only (.png, .svg, .pdf)");
}

void write_figure(const JobSpec& job, const FigureOptions& o) {
  if (o.output.empty()) throw InputError("figure: no output file: pass -o FILE.png");
  const FigureFormat format = figure_format(o.output);
  check_output_directory(o.output);
  if (o.dpi < 0 || o.dpi > 10000)
    throw InputError("--dpi: expected 1..10000, got " + std::to_string(o.dpi));
  const FigureSheet sheet = render_figure_sheet(job, o);
  if (format == FigureFormat::Png)
    write_png(o.output, compose_figure(sheet), o.dpi);
  else
    write_vector_figure(o.output, format == FigureFormat::Svg, sheet, o.dpi);
}

}  // namespace pba
