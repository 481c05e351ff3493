// A pinhole camera; near and far planes are chosen by the renderer from the frame's bounds.
#pragma once

#include <glm/vec3.hpp>

namespace pba {

struct Camera {
  glm::vec3 position{0, 0, 5};
  glm::vec3 target{0, 0, 0};
  glm::vec3 up{0, 1, 0};
  float fov_y_degrees = 40;
};

}  // namespace pba
