// The drop grid of the stability stress suite (docs/stability.md "Drops"): job files a newcomer
// writes first, built by the scene builder. Test tooling: not part of the product libraries.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "tools/stress_cases.h"

namespace pba {

struct DropSpec {
  std::string shape;  // box, sphere, cylinder, torus, capsule, bunny
  double young = 1e7;
  double height = 0.3;  // m of free fall before the impact
  int across = 6;       // phyxels across the smallest dimension
  bool rotated = false;
  double hourglass = 0;             // the job's hourglass (0 = off, the default)
  std::optional<double> damping{};  // s; empty = the job default
};

// The grid: every shape at E = 1e4 ... 1e8 with heights 0.1 to 2 m, 4 to 12 phyxels across and
// rotated starts cycled through; `quick`: three default-material drops for the test suite and
// two with the render jobs' material (hourglass 0.1, damping 0.002 s).
std::vector<DropSpec> drop_grid(bool quick);
// The case of one drop; mesh paths are relative to `root` (the repository, for assets/).
StressCase drop_case(const DropSpec& d, const std::string& root);

}  // namespace pba
