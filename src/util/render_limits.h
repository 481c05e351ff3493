// Limits of what the renderer can draw, shared by the job parser (which reports a job beyond
// them with file:line) and the renderer (which checks the settings it is given).
#pragma once

namespace pba {

constexpr int kMaxLights = 8;        // the shaders' light arrays
constexpr int kMinImageSize = 16;    // px per side a job may ask for
constexpr int kMaxImageSize = 8192;  // px per side, jobs and renderer

}  // namespace pba
