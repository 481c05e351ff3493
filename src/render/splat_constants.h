// The splat passes' constants that the renderer, its shaders (as #defines) and the CPU probe
// (render/splat_probe.h) must agree on.
#pragma once

namespace pba {

// Visibility-pass push-back ε, in splat radii (GlSplat uses 2, Twinklebear 0.5).
constexpr float kDepthOffset = 1.0f;
// Screen-space prefilter radius R_f in pixels (Lipponer's ewa_radius).
constexpr float kPrefilterPx = 1.0f;
// The attribute pass's Gaussian weight exp(-r² / (2σ²)), σ² in units of the splat radius.
constexpr float kGaussianSigma2 = 0.316f;

}  // namespace pba
