// Ghost mirrors for a clamp (docs/physics.md "The clamp"): pinned phyxels behind a clamp plane
// take minus the displacement at their mirror image in the body (an odd reflection), so the
// displacement field the free phyxels' MLS rows see is smooth across the plane and vanishes on
// it. Holding the pinned phyxels at rest instead puts a kink into the field at the plane, which
// the kernel smooths out: the discrete clamp then acts about one spacing behind the plane and
// the beam is too soft.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "sim/phyxels.h"

namespace pba {

// Ghosts for the pinned phyxels behind the plane (point, unit normal pointing into the free
// body). A ghost whose image is a free phyxel (within 1e-6 spacing: aligned lattices) takes
// that phyxel's displacement; otherwise the displacement at the image is the linear
// moving-least-squares interpolant of the free phyxels within 1.6 spacings of it (exact for
// affine fields), the radius grown up to 3 times if they do not determine it. Pinned phyxels
// whose image has no such neighbourhood stay ordinary pinned ones.
ClampGhosts clamp_ghosts(std::span<const Vec3> rest, std::span<const std::uint8_t> pinned,
                         const Vec3& point, const Vec3& normal, double spacing);

}  // namespace pba
