// `pba figure`: a filmstrip of a job at chosen simulated times (or frame numbers), panels side
// by side, for print. Same scene, renderer, camera and lights as `pba render`, so at scale 1 a
// panel at a frame time is the very frame the video shows.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "job/job_spec.h"
#include "pipeline/caption_font.h"
#include "util/image.h"

namespace pba {

enum class FigureBackground { Job, White, Transparent };

struct FigureOptions {
  std::vector<double> times;  // s; ascending, within [0, duration]
  std::vector<int> frames;    // alternatively output frame numbers (exactly one list is set)
  std::string output;         // .png, .svg or .pdf path (figure_format)
  int panel_width = 0;        // px per panel; 0 = the job's width times `scale`
  double scale = 1.0;         // panel size relative to the job's [render] width x height
  FigureBackground background = FigureBackground::Job;
  bool labels = true;  // a caption under each panel: "t = 1.00 s" (or "frame 30")
  int gap = -1;        // px between panels; -1 = 2% of the panel width
  // > 0: print resolution, written into the PNG (an SVG or PDF page is then px · 72/dpi pt,
  // otherwise 1 pt per px); captions are then 9 pt at that resolution (otherwise a twelfth of
  // the panel height).
  int dpi = 0;
  bool quiet = false;
  std::string from_cache;  // panels from this simulation cache (pipeline/sim_cache.h)
};

struct FigureLayout {
  int panel_width = 0, panel_height = 0, gap = 0, caption_height = 0;
  int panel_x(int k) const { return k * (panel_width + gap); }  // panels start at y = 0
};

// Parses "0,1.0,2.5" (times): InputError naming `option` on bad values. Frame lists are
// pipeline/frame_selection.h's, the same as render's --frames.
std::vector<double> parse_time_list(const std::string& list, const std::string& option);

// The layout render_figure uses for this job and these options (panel size, gap, caption).
FigureLayout figure_layout(const JobSpec& job, const FigureOptions& options);

// The filmstrip before it is composed: rendered panels and their captions, laid out. A PNG
// composes them into one image (compose_figure); SVG and PDF keep the captions as text
// (pipeline/figure_vector.h).
struct FigureSheet {
  FigureLayout layout;
  int width = 0, height = 0;  // px
  std::vector<Image> panels;
  std::vector<std::string> captions;    // one per panel; none without labels
  std::array<std::uint8_t, 4> paper{};  // sRGB background; alpha 0: transparent
  TextStyle ink;                        // caption size and colour
};

// Simulates the job up to the last requested time and renders the panels.
FigureSheet render_figure_sheet(const JobSpec& job, const FigureOptions& options);

// Panels on the paper, captions centred under them in the caption font.
Image compose_figure(const FigureSheet& sheet);

// render_figure_sheet, composed.
Image render_figure(const JobSpec& job, const FigureOptions& options);

enum class FigureFormat { Png, Svg, Pdf };

// The format the extension of `output` names (case-insensitive); InputError for any other.
FigureFormat figure_format(const std::string& output);

// Renders the figure and writes options.output in the format of its extension.
void write_figure(const JobSpec& job, const FigureOptions& options);

// Un-composites a render over white and the same render over black into straight RGBA: alpha
// is 0 where both show their background, 255 where the scene is opaque (sRGB in, sRGB out).
Image alpha_from_white_black(const Image& over_white, const Image& over_black);

}  // namespace pba
