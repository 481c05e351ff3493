// Phyxels of one frame as a binary little-endian PLY point cloud (ParaView, Blender, Houdini):
// vertex properties x y z vx vy vz detJ strain body (float, float..., uchar), and when a body is
// plastic (Phyxels::plastic_strain not empty) a last float `plastic`, |eps_p|_F.
#pragma once

#include <string>
#include <vector>

#include "sim/phyxels.h"

namespace pba {

// `gradients` are the deformation gradients F_i; strain is |E|_F of the Green strain.
void write_phyxel_ply(const std::string& path, const Phyxels& p,
                      const std::vector<Mat3>& gradients);

// "DIR/phyxels_00042.ply"
std::string phyxel_frame_path(const std::string& dir, int frame);

// A set of frames in DIR is complete when DIR/phyxels.json (the manifest) exists: it is
// written last, and removed when an export into DIR starts, so an interrupted or failed export
// (whose finished frames stay) is never mistaken for a finished one.
std::string phyxel_manifest_path(const std::string& dir);
void begin_phyxel_export(const std::string& dir);
// Removes frames numbered `frames` and above (left by an earlier, longer export into DIR), then
// writes the manifest: frame count, fps, phyxel count and the job file.
void finish_phyxel_export(const std::string& dir, int frames, int fps, std::size_t phyxels,
                          const std::string& job_path);

}  // namespace pba
