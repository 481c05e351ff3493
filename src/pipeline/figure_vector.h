// SVG and PDF figures through cairo: the panels are embedded as images (they are rendered
// frames), the captions stay vector glyphs of the caption font, so the page scales for print.
#pragma once

#include <string>

#include "pipeline/figure.h"

namespace pba {

// Writes `sheet` as one page of SVG (`svg`) or PDF at `path`, under a temporary name renamed
// when complete. One sheet pixel is 72/dpi pt (1 pt when dpi is 0). InternalError when cairo
// fails, with its message.
void write_vector_figure(const std::string& path, bool svg, const FigureSheet& sheet, int dpi);

}  // namespace pba
