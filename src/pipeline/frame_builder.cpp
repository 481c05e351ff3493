#include "pipeline/frame_builder.h"

#include <algorithm>

#include "sim/continuum.h"

namespace pba {

namespace {
glm::vec3 g(const Vec3& v) {
  return glm::vec3(static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z()));
}
glm::vec3 g(const Color& c) {
  return glm::vec3(c.x(), c.y(), c.z());
}
SplatClip g(const ClipLines& c) {
  return {g(c[0]), g(c[1])};
}
// The clips of `surfels` after the splats already in `frame` (none clipped where the frame or
// the surfels have no clips).
void append_clips(const Surfels& surfels, SplatFrame& frame) {
  const std::size_t before = frame.centers.size() - surfels.size();
  if (surfels.clip.empty() && frame.clips.empty()) return;
  frame.clips.resize(before);
  for (std::size_t s = 0; s < surfels.size(); ++s)
    frame.clips.push_back(surfels.clip.empty() ? SplatClip{} : g(surfels.clip[s]));
}
}  // namespace

Color diverging_color(double t) {
  t = std::clamp(t, 0.0, 1.0);
  const Color blue(0.10f, 0.25f, 0.85f), white(0.92f, 0.92f, 0.92f), red(0.85f, 0.12f, 0.10f);
  return t < 0.5 ? Color(blue + (white - blue) * static_cast<float>(2 * t))
                 : Color(white + (red - white) * static_cast<float>(2 * t - 1));
}

std::vector<Vec3d> object_colors(const JobSpec& job) {
  std::vector<Vec3d> c;
  for (const ObjectSpec& o : job.objects) c.push_back(o.color);
  return c;
}

FrameBuilder::FrameBuilder(const Simulator& sim, const Surfels& surfels,
                           const Surfels& static_surfels, const RenderSpec& render,
                           const std::vector<Vec3d>& object_colors,
                           const std::vector<std::uint8_t>& multi_surface)
    : surfels_(&surfels), static_surfels_(static_surfels), render_(render) {
  for (const Vec3d& c : object_colors)
    object_colors_.emplace_back(static_cast<float>(c[0]), static_cast<float>(c[1]),
                                static_cast<float>(c[2]));
  // Temperature view: blue at the coldest temperature of the job (air, objects, colliders),
  // red at the hottest.
  const SimulationSetup& setup = sim.setup();
  cold_ = hot_ = setup.air_temperature;
  for (const BodySetup& b : setup.bodies)
    if (b.thermal)
      cold_ = std::min(cold_, b.thermal->temperature),
      hot_ = std::max(hot_, b.thermal->temperature);
  for (const ColliderHeat& c : setup.collider_heat)
    cold_ = std::min(cold_, c.temperature), hot_ = std::max(hot_, c.temperature);
  hot_ = std::max(hot_, cold_ + 1.0);
  if (render_.view != RenderView::Surfels) return;
  const auto multi = [&](std::size_t b) { return b < multi_surface.size() && multi_surface[b]; };
  if (std::any_of(multi_surface.begin(), multi_surface.end(), [](auto m) { return m != 0; })) {
    for (std::size_t s = 0; s < surfels.size(); ++s) {
      if (multi(surfels.body[s])) continue;
      displaced_only_.center.push_back(surfels.center[s]);
      displaced_only_.axis_u.push_back(surfels.axis_u[s]);
      displaced_only_.axis_v.push_back(surfels.axis_v[s]);
      displaced_only_.color.push_back(surfels.color[s]);
      displaced_only_.body.push_back(surfels.body[s]);
      if (!surfels.clip.empty()) displaced_only_.clip.push_back(surfels.clip[s]);
    }
    surfels_ = &displaced_only_;
    multi_ =
        std::make_unique<MultiSurface>(sim.phyxels(), sim.body_begin(), surfels, multi_surface);
  }
  deformer_ = std::make_unique<SurfelDeformer>(sim.phyxels(), sim.body_begin(), *surfels_);
  // Bodies that flow without melting keep the original rows to fit F against the origin
  // (surface/origin_gradient.h). Melting bodies keep F G: their liquid flows far from the
  // original neighbourhoods, and G follows only the solid part of F.
  if (sim.reference_update()) {
    bool any = false;
    for (const BodySetup& b : setup.bodies) {
      const bool flows = b.material.plasticity && b.material.plasticity->flow > 0;
      fit_bodies_.push_back(flows && !b.melting);
      any |= fit_bodies_.back() != 0;
    }
    if (any) origin_fit_ = std::make_unique<OriginGradient>(sim.phyxels(), sim.neighborhoods());
  }
}

SplatFrame FrameBuilder::build(const Simulator& sim, const std::vector<Mat3>& gradients) {
  SplatFrame frame;
  const Phyxels& p = sim.phyxels();
  if (deformer_) {
    const std::vector<Mat3>* f = &gradients;
    if (!p.liquid_fraction.empty()) {
      // A liquid's F against its old rest shape is meaningless (it would fling surfels about):
      // melted phyxels carry their surfels by displacement alone, F blended towards I.
      liquid_gradients_ = gradients;
      for (std::size_t i = 0; i < p.size(); ++i) {
        const double phi = p.liquid_fraction[i];
        if (phi > 0) liquid_gradients_[i] = (1 - phi) * gradients[i] + phi * Mat3::Identity();
      }
      f = &liquid_gradients_;
    }
    // After a reference update the surfels still hang on the original rest state (the multi
    // surface's anchors too).
    const ReferenceUpdate* ref = sim.reference_update();
    if (ref) {
      origin_gradients_ = ref->origin_gradients(*f);
      f = &origin_gradients_;
      if (origin_fit_) {
        origin_fit_->compute(p, fit_bodies_, origin_gradients_, fitted_gradients_);
        f = &fitted_gradients_;
      }
    }
    const std::vector<Vec3>& rest = ref ? ref->origin() : p.rest;
    deformer_->deform(p, rest, *f, *surfels_, deformed_);
    const std::size_t n = surfels_->size();
    frame.centers.resize(n);
    frame.axis_u.resize(n);
    frame.axis_v.resize(n);
    frame.colors.resize(n);
    for (std::size_t s = 0; s < n; ++s) {
      frame.centers[s] = g(deformed_.center[s]);
      frame.axis_u[s] = g(deformed_.axis_u[s]);
      frame.axis_v[s] = g(deformed_.axis_v[s]);
      frame.colors[s] = g(surfels_->color[s]);
    }
    append_clips(*surfels_, frame);
    if (multi_) {
      multi_->update(p, rest, *f);
      const Surfels& m = multi_->surfels();
      for (std::size_t s = 0; s < m.size(); ++s) {
        frame.centers.push_back(g(m.center[s]));
        frame.axis_u.push_back(g(m.axis_u[s]));
        frame.axis_v.push_back(g(m.axis_v[s]));
        frame.colors.push_back(g(m.color[s]));
      }
      append_clips(m, frame);
    }
    append_static(frame);
    return frame;
  }
  // Phyxel view: spheres of half the local spacing, coloured by the chosen scalar.
  const std::size_t n = p.size();
  frame.sphere_centers.resize(n);
  frame.sphere_radii.resize(n);
  frame.sphere_colors.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    frame.sphere_centers[i] = g(p.position[i]);
    frame.sphere_radii[i] = static_cast<float>(0.4 * p.mean_spacing[i]);
    Color c = object_colors_[p.body[i]];
    if (render_.phyxel_color == "strain")
      c = diverging_color(0.5 + 5.0 * green_strain(gradients[i]).norm());
    else if (render_.phyxel_color == "detJ")
      c = diverging_color(0.5 + 2.5 * (gradients[i].determinant() - 1.0));
    else if (render_.phyxel_color == "plastic" && !p.plastic_strain.empty())
      c = diverging_color(0.5 + 2.5 * p.plastic_strain[i].norm());
    else if (render_.phyxel_color == "speed")
      c = diverging_color(0.5 + 0.25 * p.velocity[i].norm());
    else if (render_.phyxel_color == "temperature" && !p.temperature.empty())
      c = diverging_color((p.temperature[i] - cold_) / (hot_ - cold_));
    frame.sphere_colors[i] = g(c);
  }
  append_static(frame);
  return frame;
}

std::vector<std::uint16_t> FrameBuilder::splat_bodies() const {
  std::vector<std::uint16_t> b;
  if (deformer_) {
    b = surfels_->body;
    if (multi_) b.insert(b.end(), multi_->surfels().body.begin(), multi_->surfels().body.end());
  }
  b.resize(b.size() + static_surfels_.size(), kStaticBody);
  return b;
}

void FrameBuilder::append_static(SplatFrame& frame) const {
  for (std::size_t s = 0; s < static_surfels_.size(); ++s) {
    frame.centers.push_back(g(static_surfels_.center[s]));
    frame.axis_u.push_back(g(static_surfels_.axis_u[s]));
    frame.axis_v.push_back(g(static_surfels_.axis_v[s]));
    frame.colors.push_back(g(static_surfels_.color[s]));
  }
  append_clips(static_surfels_, frame);
}

}  // namespace pba
