// Ghost mirrors for a clamp (docs/physics.md "The clamp"): pinned phyxels behind a clamp plane
// take the displacement of their mirror image in the body, reflected oddly (u_ghost = -u_mirror),
// so the displacement field the free phyxels' MLS rows see is smooth across the plane and
// vanishes on it. Holding the pinned phyxels at rest instead puts a kink into the field at the
// plane, which the kernel smooths out: the discrete clamp then acts about one spacing behind
// the plane and the beam is too soft.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "sim/phyxels.h"

namespace pba {

// For each phyxel: the index of the free phyxel within `tolerance` of its reflection through
// the plane (point, unit normal pointing into the free body), for pinned phyxels behind the
// plane; kNoMirror for all others, for pinned ones without such an image (they stay at rest)
// and for a second pinned phyxel that would share an image (partners are one-to-one).
std::vector<std::uint32_t> clamp_mirrors(std::span<const Vec3> rest,
                                         std::span<const std::uint8_t> pinned, const Vec3& point,
                                         const Vec3& normal, double tolerance);

}  // namespace pba
