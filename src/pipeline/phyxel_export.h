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

}  // namespace pba
