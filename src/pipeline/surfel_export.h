// The surface of one frame as a binary little-endian PLY point cloud for Blender, ParaView,
// MeshLab and CloudCompare: vertex properties x y z nx ny nz radius (float), red green blue
// (uchar, sRGB) and body (ushort: the object's index in the job, 65535 for the colliders'
// surfaces), one vertex per splat (surfels of every object and the colliders' surfaces).
// radius is that of the circle of the splat's area, sqrt(|u| |v|); the normal is
// normalize(u x v). Also the series file that opens a folder of frames as one time series.
#pragma once

#include <string>
#include <vector>

#include "render/splat_frame.h"

namespace pba {

// `bodies`: one per splat (FrameBuilder::splat_bodies).
void write_surfel_ply(const std::string& path, const SplatFrame& frame,
                      const std::vector<std::uint16_t>& bodies);

// "DIR/surfels_00042.ply"
std::string surfel_frame_path(const std::string& dir, int frame);

// ParaView's file-series index ("NAME.ply.series", JSON): each file's name (relative to the
// series file) and simulated time, so File > Open shows the frames as one time series.
void write_series_file(const std::string& path, const std::vector<std::string>& names,
                       const std::vector<double>& times);

}  // namespace pba
