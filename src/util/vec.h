// Plain 3-vectors for the leaf stages that must not depend on Eigen or glm (job specs).
#pragma once

#include <array>

namespace pba {
using Vec3d = std::array<double, 3>;
}  // namespace pba
