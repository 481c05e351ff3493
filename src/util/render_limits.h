// Limits and defaults of what the renderer draws, shared by the job parser (which reports a job
// beyond the limits with file:line, and starts a job's [render] and [[light]] from the defaults)
// and the renderer (which checks the settings it is given and starts from the same defaults).
#pragma once

namespace pba {

constexpr int kMaxLights = 8;        // the shaders' light arrays
constexpr int kMinImageSize = 16;    // px per side a job may ask for
constexpr int kMaxImageSize = 8192;  // px per side, jobs and renderer

// The defaults, written once: RenderSpec (job/job_spec.h) and RenderSettings
// (render/render_settings.h) both start from them.
namespace render_default {
constexpr int width = 1280, height = 720;    // px
constexpr int samples = 1;                   // per pixel
constexpr double background[3] = {1, 1, 1};  // linear RGB
constexpr bool ground = true, shadows = true;
constexpr double exposure = 1;
constexpr double light_direction[3] = {-0.4, -1.0, -0.6};  // the way the light travels
constexpr double light_color[3] = {1, 1, 1};
constexpr double light_intensity = 1;
}  // namespace render_default

}  // namespace pba
