// Job files that several tests run, written once: the wax box on a hot plate (heat, melting,
// the liquid), the sphere dropped on a plane that the signal tests interrupt, and a scene slow
// to build.
#pragma once

#include <string>

namespace pba::test {

// A wax box (8 cm, 2 cm phyxels) on a plate at 430 K in air at 300 K: it melts from the bottom
// within a second. `object_keys` go into the box's table (a name, the surface), `tables` after
// the collider.
inline std::string wax_box_on_a_hot_plate(const std::string& object_keys,
                                          const std::string& tables = "") {
  return R"([simulation]
air_temperature = 300.0
[[object]]
shape = "box"
size = [0.08, 0.08, 0.08]
position = [0.0, 0.04, 0.0]
phyxel_spacing = 0.02
)" + object_keys +
         R"([object.material]
density = 900.0
young = 2.0e5
[object.material.heat]
conductivity = 5000.0
heat_capacity = 2500.0
temperature = 300.0
[object.material.melting]
start = 318.0
end = 328.0
viscosity = 30.0
[[collider]]
type = "plane"
temperature = 430.0
heat_transfer = 100000.0
)" + tables;
}

// A 10 cm sphere dropped from 0.3 m onto a plane, for `duration` seconds with phyxels `spacing`
// apart (TOML numbers). `material`: its [object.material] table ("" for the defaults),
// `collider`: more keys of the plane, `tables`: what follows ([camera], [render], ...).
inline std::string falling_sphere_job(const std::string& duration, const std::string& spacing,
                                      const std::string& material, const std::string& collider,
                                      const std::string& tables) {
  return "[simulation]\nduration = " + duration + R"(
[[object]]
shape = "sphere"
size = [0.1]
position = [0.0, 0.3, 0.0]
phyxel_spacing = )" +
         spacing + "\nneighbors = 12\n" + material + "[[collider]]\ntype = \"plane\"\n" + collider +
         tables;
}

// The soft, undamped sphere material: it bounces for the whole run.
inline const char* kSoftUndamped = "[object.material]\nyoung = 5.0e4\ndamping = 0.0\n";

// The camera on the falling sphere and a small image at `fps` frames per second.
inline std::string sphere_view(const std::string& width, const std::string& height,
                               const std::string& fps) {
  return R"([camera]
position = [0.0, 0.3, 0.8]
target = [0.0, 0.15, 0.0]
[render]
width = )" +
         width + "\nheight = " + height + "\nfps = " + fps + "\n";
}

// About 350k phyxels: sampling and the rest-state neighbourhoods take seconds, far longer than
// a test waits before it signals the process or reads its mappings.
inline const char* kSlowSceneJob = R"(
[[object]]
shape = "sphere"
size = [0.1]
phyxel_spacing = 0.0025
neighbors = 12
[camera]
position = [0.0, 0.3, 0.8]
target = [0.0, 0.0, 0.0]
[render]
width = 64
height = 48
)";

}  // namespace pba::test
