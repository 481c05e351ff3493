#include "render/splat_renderer.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "render/gl_util.h"
#include "render/screen_area.h"
#include "render/shading_regions.h"
#include "render/splat_constants.h"
#include "render/splat_culling.h"
#include "render/supersample.h"
#include "render/view_setup.h"
#include "util/error.h"
#include "util/render_limits.h"

namespace pba {
namespace {

// Shadow pass push-back, in splat radii, away from the light: a receiver within this of the
// lit surface is not shadowed by its own neighbours, whose tangent discs stand out of the
// curved surface (self-shadowing acne).
constexpr float kShadowDepthOffset = 1.0f;
// The ground disc fades out between 0.5 and 1 times this many scene radii.
constexpr float kGroundRadiusScale = 4.0f;
// The frame's splats are culled, uploaded and drawn in chunks of this many, each followed by a
// glFlush: llvmpipe rasterizes a scene only once it is flushed (or full, at tens of MB of
// binned points), so its threads rasterize one chunk while the GL thread culls and bins the
// next. Same pixels: scenes are rasterized in order, and the blended pass draws the points and
// then the quads in the frame's order, as one draw of each would.
constexpr size_t kSplatsPerChunk = 65536;

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point& start) {
  const auto now = Clock::now();
  const double ms = std::chrono::duration<double, std::milli>(now - start).count();
  start = now;
  return ms;
}

// Uniform setters by name; a location of -1 (optimized out) is ignored by GL.
GLint loc(GLuint p, const char* name) {
  return glGetUniformLocation(p, name);
}
void set(GLuint p, const char* n, float v) {
  glProgramUniform1f(p, loc(p, n), v);
}
void set(GLuint p, const char* n, int v) {
  glProgramUniform1i(p, loc(p, n), v);
}
void set(GLuint p, const char* n, bool v) {
  glProgramUniform1i(p, loc(p, n), v ? 1 : 0);
}
void set(GLuint p, const char* n, const glm::vec2& v) {
  glProgramUniform2fv(p, loc(p, n), 1, glm::value_ptr(v));
}
void set(GLuint p, const char* n, const glm::vec3& v) {
  glProgramUniform3fv(p, loc(p, n), 1, glm::value_ptr(v));
}
void set(GLuint p, const char* n, const glm::mat4& m) {
  glProgramUniformMatrix4fv(p, loc(p, n), 1, GL_FALSE, glm::value_ptr(m));
}
void set_planes(GLuint p, const std::array<glm::vec4, 6>& planes) {
  glProgramUniform4fv(p, loc(p, "u_frustum"), 6, glm::value_ptr(planes[0]));
}

}  // namespace

// The splat passes' programs: as quads and as points, for the visibility (and shadow) and the
// attribute pass.
struct SplatPrograms {
  GLuint visibility = 0, attribute = 0, point_visibility = 0, point_attribute = 0;
};

// The splats one view draws: the first `points` as points, the next `quads` as quads.
struct Counts {
  size_t points = 0, quads = 0;
};

// One chunk of the frame's splats (kSplatsPerChunk), culled for the view being drawn: storage
// buffers 0–3 (centers, axis_u, axis_v, colors) and 10 (clip lines), the points first.
struct SplatChunk {
  std::array<GLuint, 5> buffers{};
  Counts drawn;
};

// The shading variants (shading_regions.h, shade.frag.glsl), one per ShadingRegions member.
enum Shading {
  kShadeFullOutline,     // kShadeFull with edge anti-aliasing (none without it)
  kShadeLitOutline,      // kShadeLit with edge anti-aliasing (none without it)
  kShadeFull,            // splats, shadows (without shadows: the same as kShadeLit)
  kShadeLit,             // splats, no shadow-map reads
  kShadeGroundShadowed,  // ground only, shadows (none without ground or shadows)
  kShadeGround,          // ground only (none without ground)
  kShadeInnerGround,     // the ground's one colour where it fades by nothing (none without)
  kShadeBackground,      // the background colour
  kShadings
};

struct SplatRendererGl {
  // Indexed by whether the frame has clip lines; the clipped ones are made for the first
  // frame that has them.
  std::array<SplatPrograms, 2> splats{};
  GLuint sphere = 0, mesh = 0;
  std::array<GLuint, kShadings> shade{};  // by Shading; 0 where the settings need none
  GLuint splat_vao = 0, shade_vao = 0;
  GLuint region_vao = 0, region_vbo = 0;  // the shading regions' rectangles as triangles
  std::vector<SplatChunk> chunks;  // as many as the largest frame had, `used_chunks` of them now
  size_t used_chunks = 0;
  DrawnSplats drawn;                   // where the last view's chunks lie
  DrawnSplats casters;                 // where the shadow map's splats lie
  std::array<GLuint, 3> sphere_vbo{};  // storage buffers 4–6: centers, radii, colors
  std::array<GLuint, 3> mesh_vbo{};    // storage buffers 7–9: vertices, normals, colors
  int scale = 1;                       // supersampling: scale × scale samples per pixel
  int width = 0, height = 0;           // the render targets: the image times `scale`
  GLuint quad_indices = 0;             // 6 indices (2 triangles) per quad
  size_t quad_capacity = 0;
  GLuint color_sum = 0, normal_sum = 0, depth = 0, accum_fbo = 0;
  GLuint output = 0, output_fbo = 0;
  GLuint shadow_map = 0, shadow_fbo = 0;
  // Where the last frame may have left other values than the clear ones, in the accumulation
  // targets and in the shadow map (the whole of each before the first frame): clearing that
  // leaves the whole target cleared.
  PixelRect accum_written, shadow_written;
  std::vector<std::uint8_t> pixels;
  SplatSelection selected;  // scratch: the splats of one chunk a view draws
};

namespace {

using Gl = SplatRendererGl;

// InputError for settings the renderer cannot draw; returns the supersampling scale.
int check_settings(const RenderSettings& s) {
  const int scale = supersample_scale(s.samples);
  if (scale == 0)
    throw InputError("render samples must be 1, 4 or 16, got " + std::to_string(s.samples));
  if (s.width <= 0 || s.height <= 0 || s.width > kMaxImageSize || s.height > kMaxImageSize ||
      s.width * scale > 16384 || s.height * scale > 16384)
    throw InputError("render size times the samples' scale must be 1..16384 pixels per side, got " +
                     std::to_string(s.width) + "x" + std::to_string(s.height) + " at " +
                     std::to_string(s.samples) + " samples");
  if (!(s.exposure > 0)) throw InputError("render exposure must be > 0");
  if (s.shadow_map_size <= 0 || s.shadow_map_size > 16384)
    throw InputError("shadow map size must be 1..16384, got " + std::to_string(s.shadow_map_size));
  if (static_cast<int>(s.lights.size()) > kMaxLights)
    throw InputError("at most " + std::to_string(kMaxLights) + " lights, got " +
                     std::to_string(s.lights.size()));
  for (const auto& l : s.lights)
    if (!(glm::length(l.direction) > 0)) throw InputError("light direction must not be zero");
  if (!(glm::length(s.ground_normal) > 0)) throw InputError("ground normal must not be zero");
  return scale;
}

// The splat passes' programs for frames with clip lines or without.
SplatPrograms make_splat_programs(const RenderSettings& s, bool clipped) {
  auto program = [&](const char* vertex, const char* fragment, bool points) {
    char prefilter[32], sigma2[32];
    std::snprintf(prefilter, sizeof prefilter, "%.9g", kPrefilterPx);
    std::snprintf(sigma2, sizeof sigma2, "%.9g", kGaussianSigma2);
    const std::string defines = std::string("#define PBA_POINTS ") + (points ? "1" : "0") +
                                "\n#define PBA_EDGE_AA " + (s.edge_antialiasing ? "1" : "0") +
                                "\n#define PBA_CLIPPED " + (clipped ? "1" : "0") +
                                "\n#define PBA_PREFILTER_PX " + prefilter +
                                "\n#define PBA_GAUSSIAN_SIGMA2 " + sigma2 + "\n";
    return gl::make_program(s.shader_dir,
                            {{GL_VERTEX_SHADER, vertex}, {GL_FRAGMENT_SHADER, fragment}}, defines);
  };
  SplatPrograms p;
  p.visibility = program("splat.vert.glsl", "splat_visibility.frag.glsl", false);
  p.attribute = program("splat.vert.glsl", "splat_attribute.frag.glsl", false);
  p.point_visibility = program("splat_point.vert.glsl", "splat_visibility.frag.glsl", true);
  p.point_attribute = program("splat_point.vert.glsl", "splat_attribute.frag.glsl", true);
  return p;
}

// The splat passes without clip lines, the sphere and mesh programs and the shading variants;
// `s` has at least one light.
void make_programs(Gl& g, const RenderSettings& s) {
  const std::string& dir = s.shader_dir;
  g.splats[0] = make_splat_programs(s, false);
  g.sphere = gl::make_program(
      dir, {{GL_VERTEX_SHADER, "sphere.vert.glsl"}, {GL_FRAGMENT_SHADER, "sphere.frag.glsl"}});
  g.mesh = gl::make_program(
      dir, {{GL_VERTEX_SHADER, "mesh.vert.glsl"}, {GL_FRAGMENT_SHADER, "mesh.frag.glsl"}});
  auto shade_program = [&](Shading v) {
    auto flag = [](bool on) { return on ? "1" : "0"; };
    const bool outline = v == kShadeFullOutline || v == kShadeLitOutline;
    const bool shadows =
        v == kShadeFull || v == kShadeFullOutline ? s.shadows : v == kShadeGroundShadowed;
    const std::string defines =
        "#define PBA_LIGHT_COUNT " + std::to_string(s.lights.size()) + "\n#define PBA_SHADOWS " +
        flag(shadows) + "\n#define PBA_GROUND " + flag(s.ground) + "\n#define PBA_SPLATS " +
        flag(outline || v == kShadeFull || v == kShadeLit) + "\n#define PBA_INNER_GROUND " +
        flag(v == kShadeInnerGround) + "\n#define PBA_BACKGROUND_ONLY " +
        flag(v == kShadeBackground) + "\n#define PBA_EDGE_AA " + flag(outline) + "\n";
    return gl::make_program(
        dir, {{GL_VERTEX_SHADER, "shade.vert.glsl"}, {GL_FRAGMENT_SHADER, "shade.frag.glsl"}},
        defines);
  };
  for (int v = 0; v < kShadings; ++v) {
    const bool needed = v == kShadeGroundShadowed                     ? s.ground && s.shadows
                        : v == kShadeGround || v == kShadeInnerGround ? s.ground
                        : v == kShadeLit                              ? s.shadows
                        : v == kShadeFullOutline                      ? s.edge_antialiasing
                        : v == kShadeLitOutline ? s.edge_antialiasing && s.shadows
                                                : true;
    if (needed) g.shade[v] = shade_program(static_cast<Shading>(v));
  }
  if (!s.shadows) g.shade[kShadeLit] = g.shade[kShadeFull];
  if (!s.shadows) g.shade[kShadeLitOutline] = g.shade[kShadeFullOutline];
}

// No vertex attributes: the shaders pull splat data from storage buffers by gl_VertexID.
// (Instanced draws cost ~0.5 µs per instance in llvmpipe's draw module, which loops over
// instances; one indexed draw of 2 triangles per splat does not.)
void make_buffers(Gl& g) {
  glGenBuffers(3, g.sphere_vbo.data());
  glGenBuffers(3, g.mesh_vbo.data());
  glGenBuffers(1, &g.quad_indices);
  glGenVertexArrays(1, &g.splat_vao);
  glBindVertexArray(g.splat_vao);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.quad_indices);
  glGenVertexArrays(1, &g.shade_vao);
  glGenVertexArrays(1, &g.region_vao);
  glGenBuffers(1, &g.region_vbo);
  glBindVertexArray(g.region_vao);
  glBindBuffer(GL_ARRAY_BUFFER, g.region_vbo);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
  glEnableVertexAttribArray(0);
  glBindVertexArray(0);
  gl::check("vertex arrays");
}

// The accumulation targets (two RGBA32F MRTs and a float depth) and the sRGB output.
void make_targets(Gl& g) {
  g.color_sum = gl::make_texture(GL_RGBA32F, g.width, g.height);
  g.normal_sum = gl::make_texture(GL_RGBA32F, g.width, g.height);
  g.depth = gl::make_texture(GL_DEPTH_COMPONENT32F, g.width, g.height);
  glGenFramebuffers(1, &g.accum_fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, g.accum_fbo);
  glFramebufferTexture2D(GL_DRAW_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, g.color_sum, 0);
  glFramebufferTexture2D(GL_DRAW_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_TEXTURE_2D, g.normal_sum, 0);
  glFramebufferTexture2D(GL_DRAW_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, g.depth, 0);
  const GLenum buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  glDrawBuffers(2, buffers);
  gl::check_framebuffer("accumulation");

  g.output = gl::make_texture(GL_RGBA8, g.width, g.height);
  glGenFramebuffers(1, &g.output_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, g.output_fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, g.output, 0);
  gl::check_framebuffer("output");
}

// Shadow map: depth compare with linear filtering gives 2×2 PCF per tap; lit outside.
void make_shadow_map(Gl& g, int size) {
  g.shadow_map = gl::make_texture(GL_DEPTH_COMPONENT32F, size, size);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_BORDER);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_BORDER);
  const float border[4] = {1, 1, 1, 1};
  glTexParameterfv(GL_TEXTURE_2D, GL_TEXTURE_BORDER_COLOR, border);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  glGenFramebuffers(1, &g.shadow_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, g.shadow_fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, g.shadow_map, 0);
  glDrawBuffer(GL_NONE);
  glReadBuffer(GL_NONE);
  gl::check_framebuffer("shadow");
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void set_constant_uniforms(const Gl& g, const RenderSettings& s) {
  glEnable(GL_PROGRAM_POINT_SIZE);
  for (GLuint p : g.shade) {
    if (p == 0) continue;
    set(p, "u_color_sum", 0);
    set(p, "u_normal_sum", 1);
    set(p, "u_shadow_map", 2);
    set(p, "u_viewport", glm::vec2(g.width, g.height));
    set(p, "u_exposure", s.exposure);
    set(p, "u_ambient", s.ambient);
    set(p, "u_specular", s.specular);
    set(p, "u_shininess", s.shininess);
    set(p, "u_background", s.background);
    set(p, "u_ground_color", s.ground_color);
  }
}

}  // namespace

SplatRenderer::SplatRenderer(const RenderSettings& settings)
    : settings_(settings), context_(make_osmesa_context()), gl_(std::make_unique<Gl>()) {
  const int scale = check_settings(settings_);
  if (settings_.lights.empty()) settings_.lights.push_back(DirectionalLight{});
  const RenderSettings& s = settings_;
  Gl& g = *gl_;
  g.scale = scale;
  g.width = s.width * scale;
  g.height = s.height * scale;
  make_programs(g, s);
  make_buffers(g);
  make_targets(g);
  make_shadow_map(g, s.shadows ? s.shadow_map_size : 1);
  g.accum_written = {0, 0, g.width, g.height};
  g.shadow_written = {0, 0, s.shadow_map_size, s.shadow_map_size};
  set_constant_uniforms(g, s);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  g.pixels.resize(static_cast<size_t>(g.width) * g.height * 4);
  gl::check("SplatRenderer setup");
}

SplatRenderer::~SplatRenderer() {
  try {
    context_->make_current();
  } catch (...) {
    return;  // nothing can be freed without the context; it goes with it
  }
  Gl& g = *gl_;
  for (const SplatPrograms& p : g.splats)
    for (GLuint program : {p.visibility, p.attribute, p.point_visibility, p.point_attribute})
      glDeleteProgram(program);  // 0 is ignored
  for (int v = 0; v < kShadings; ++v)
    if (!(v == kShadeLit && g.shade[kShadeLit] == g.shade[kShadeFull]) &&
        !(v == kShadeLitOutline && g.shade[kShadeLitOutline] == g.shade[kShadeFullOutline]))
      glDeleteProgram(g.shade[v]);
  glDeleteProgram(g.sphere);
  glDeleteProgram(g.mesh);
  const GLuint vaos[3] = {g.splat_vao, g.shade_vao, g.region_vao};
  glDeleteVertexArrays(3, vaos);
  glDeleteBuffers(1, &g.region_vbo);
  for (const SplatChunk& c : g.chunks) glDeleteBuffers(5, c.buffers.data());
  glDeleteBuffers(3, g.sphere_vbo.data());
  glDeleteBuffers(3, g.mesh_vbo.data());
  glDeleteBuffers(1, &g.quad_indices);
  const GLuint fbos[3] = {g.accum_fbo, g.output_fbo, g.shadow_fbo};
  glDeleteFramebuffers(3, fbos);
  const GLuint textures[5] = {g.color_sum, g.normal_sum, g.depth, g.output, g.shadow_map};
  glDeleteTextures(5, textures);
}

std::string SplatRenderer::gl_description() const {
  context_->make_current();
  auto str = [](GLenum e) {
    const auto* s = reinterpret_cast<const char*>(glGetString(e));
    return std::string(s ? s : "?");
  };
  return str(GL_RENDERER) + "; OpenGL " + str(GL_VERSION) + "; GLSL " +
         str(GL_SHADING_LANGUAGE_VERSION);
}

namespace {

// Uploads `first` followed by `second` into storage buffer `binding` (never empty: GL wants
// storage behind it).
template <typename T>
void upload(GLuint buffer, GLuint binding, const std::vector<T>& first,
            const std::vector<T>& second = {}) {
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, buffer);
  // Orphan and refill: the previous frame's contents are not needed.
  const size_t bytes_first = first.size() * sizeof(T),
               bytes = bytes_first + second.size() * sizeof(T);
  glBufferData(GL_SHADER_STORAGE_BUFFER, static_cast<GLsizeiptr>(std::max<size_t>(bytes, 16)),
               nullptr, GL_STREAM_DRAW);
  if (!first.empty())
    glBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, static_cast<GLsizeiptr>(bytes_first),
                    first.data());
  if (!second.empty())
    glBufferSubData(GL_SHADER_STORAGE_BUFFER, static_cast<GLintptr>(bytes_first),
                    static_cast<GLsizeiptr>(bytes - bytes_first), second.data());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, binding, buffer);
}

void set_view(GLuint program, const View& v) {
  set(program, "u_view", v.view);
  set(program, "u_proj", v.proj);
  set(program, "u_ortho", v.ortho);
  set(program, "u_viewport", v.viewport);
  set_planes(program, frustum_planes(v.proj));
}

void check_frame(const SplatFrame& frame, const Camera& camera) {
  const size_t n = frame.centers.size();
  PBA_CHECK_EQ(frame.axis_u.size(), n);
  PBA_CHECK_EQ(frame.axis_v.size(), n);
  PBA_CHECK_EQ(frame.colors.size(), n);
  PBA_CHECK(frame.clips.empty() || frame.clips.size() == n);
  const size_t n_spheres = frame.sphere_centers.size();
  PBA_CHECK_EQ(frame.sphere_radii.size(), n_spheres);
  PBA_CHECK_EQ(frame.sphere_colors.size(), n_spheres);
  const size_t n_mesh_vertices = frame.triangle_vertices.size();
  PBA_CHECK_EQ(n_mesh_vertices % 3, 0u);
  PBA_CHECK_EQ(frame.triangle_normals.size(), n_mesh_vertices);
  PBA_CHECK_EQ(frame.triangle_colors.size(), n_mesh_vertices);
  if (!(glm::length(camera.target - camera.position) > 0))
    throw InputError("camera position and target coincide");
}

// Uploads the spheres and triangles of `frame` (storage buffers 4–9) and grows the quad index
// buffer to the frame's splats and spheres.
void upload_shapes(Gl& g, const SplatFrame& frame) {
  upload(g.sphere_vbo[0], 4, frame.sphere_centers);
  upload(g.sphere_vbo[1], 5, frame.sphere_radii);
  upload(g.sphere_vbo[2], 6, frame.sphere_colors);
  upload(g.mesh_vbo[0], 7, frame.triangle_vertices);
  upload(g.mesh_vbo[1], 8, frame.triangle_normals);
  upload(g.mesh_vbo[2], 9, frame.triangle_colors);
  const size_t quads = std::max(frame.centers.size(), frame.sphere_centers.size());
  if (quads <= g.quad_capacity) return;
  // Quad q is the strip corners 4q..4q+3 as two triangles, same winding as a strip.
  g.quad_capacity = std::max(quads, 2 * g.quad_capacity);
  std::vector<GLuint> indices(6 * g.quad_capacity);
  for (size_t q = 0; q < g.quad_capacity; ++q) {
    const auto b = static_cast<GLuint>(4 * q);
    const GLuint quad[6] = {b, b + 1, b + 2, b + 2, b + 1, b + 3};
    std::copy_n(quad, 6, &indices[6 * q]);
  }
  glBindVertexArray(g.splat_vao);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * 4), indices.data(),
               GL_STATIC_DRAW);
}

// The splat programs for `frame` (with or without clip lines).
const SplatPrograms& splat_programs(const Gl& g, const SplatFrame& frame) {
  return g.splats[frame.clips.empty() ? 0 : 1];
}

void bind_chunk(const SplatChunk& c) {
  for (GLuint k = 0; k < 4; ++k) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, k, c.buffers[k]);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 10, c.buffers[4]);
}

// Uploads the splats begin..end-1 of `frame` facing view `v` into chunk `c`, the points first,
// then the quads, and binds it.
void upload_front_facing(Gl& g, const SplatFrame& frame, size_t begin, size_t end, const View& v,
                         const glm::vec3& eye_or_direction, SplatChunk& c) {
  SplatSelection& sel = g.selected;
  if (v.ortho)
    select_front_facing_orthographic(frame, begin, end, eye_or_direction, v, kPrefilterPx, sel);
  else
    select_front_facing_perspective(frame, begin, end, eye_or_direction, v, kPrefilterPx, sel);
  upload(c.buffers[0], 0, sel.points.centers, sel.quads.centers);
  upload(c.buffers[1], 1, sel.points.axis_u, sel.quads.axis_u);
  upload(c.buffers[2], 2, sel.points.axis_v, sel.quads.axis_v);
  upload(c.buffers[3], 3, sel.points.colors, sel.quads.colors);
  upload(c.buffers[4], 10, sel.points.clips, sel.quads.clips);  // empty: 16 bytes
  c.drawn = Counts{sel.points.size(), sel.quads.size()};
  g.drawn.merge(sel.drawn);
}

// The bound chunk's points (vertex i = splat i) or quads (vertices 4i..4i+3 of splat i, after
// the points: the base vertex skips them).
void draw_points(const SplatChunk& c, GLuint program) {
  if (c.drawn.points == 0) return;
  glUseProgram(program);
  glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(c.drawn.points));
}
void draw_quads(const SplatChunk& c, GLuint program) {
  if (c.drawn.quads == 0) return;
  glUseProgram(program);
  glDrawElementsBaseVertex(GL_TRIANGLES, static_cast<GLsizei>(6 * c.drawn.quads), GL_UNSIGNED_INT,
                           nullptr, static_cast<GLint>(4 * c.drawn.points));
}

void set_splat_view(GLuint point_program, GLuint quad_program, const View& v, float depth_offset) {
  for (GLuint program : {point_program, quad_program}) {
    set_view(program, v);
    set(program, "u_depth_offset", depth_offset);
  }
}

// The frame's spheres and triangles.
void draw_shapes(const Gl& g, const SplatFrame& frame, const View& v) {
  const size_t n_spheres = frame.sphere_centers.size();
  if (n_spheres > 0) {
    set_view(g.sphere, v);
    glUseProgram(g.sphere);
    glBindVertexArray(g.splat_vao);
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(6 * n_spheres), GL_UNSIGNED_INT, nullptr);
  }
  const size_t n_mesh_vertices = frame.triangle_vertices.size();
  if (n_mesh_vertices > 0) {
    set(g.mesh, "u_view", v.view);
    set(g.mesh, "u_proj", v.proj);
    glUseProgram(g.mesh);
    glBindVertexArray(g.shade_vao);  // no index buffer: vertex k is soup vertex k
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(n_mesh_vertices));
  }
}

// A depth-only pass (the shadow map, the visibility pass): culls, uploads and draws the splats
// facing `v` chunk by chunk (the depth test keeps the nearest whatever the order), then the
// spheres and triangles. Leaves the chunks for the attribute pass.
void draw_depth(Gl& g, const SplatFrame& frame, GLuint point_program, GLuint quad_program,
                const View& v, const glm::vec3& eye_or_direction, float depth_offset) {
  set_splat_view(point_program, quad_program, v, depth_offset);
  glBindVertexArray(g.splat_vao);
  const size_t n = frame.centers.size();
  g.used_chunks = (n + kSplatsPerChunk - 1) / kSplatsPerChunk;
  while (g.chunks.size() < g.used_chunks) {
    g.chunks.emplace_back();
    glGenBuffers(5, g.chunks.back().buffers.data());
  }
  g.drawn.reset(v);
  for (size_t k = 0; k < g.used_chunks; ++k) {
    SplatChunk& c = g.chunks[k];
    const size_t begin = k * kSplatsPerChunk;
    upload_front_facing(g, frame, begin, std::min(n, begin + kSplatsPerChunk), v, eye_or_direction,
                        c);
    draw_points(c, point_program);
    draw_quads(c, quad_program);
    glFlush();
  }
  draw_shapes(g, frame, v);
}

// Whether the splats bound all a view of `frame` draws: it has no spheres or triangles.
bool splats_only(const SplatFrame& frame) {
  return frame.sphere_centers.empty() && frame.triangle_vertices.empty();
}

// The pixels of view `v` that a draw_depth of `frame` (and the attribute pass after it) can
// have written: those of the splats it drew (`drawn`), or all with spheres or triangles.
PixelRect written_rect(const SplatFrame& frame, const View& v, const DrawnSplats& drawn) {
  return splats_only(frame) ? drawn_rect(v, drawn, kPrefilterPx) : viewport_rect(v);
}

// Shadow map: depth of all splats and spheres seen from lights[0], orthographic, pushed back
// by kShadowDepthOffset. Splats facing away from the light are culled (half the work): on
// closed surfaces the lit side casts the same shadow. Sets the full shading variant's shadow
// uniforms for camera view `cam` and returns the map's footprint.
ShadowFootprint shadow_pass(Gl& g, const SplatFrame& frame, const RenderSettings& s,
                            const Bounds& bounds, const View& cam) {
  const View light = light_view(s.lights[0].direction, bounds, s.shadow_map_size);
  const float r = bounds.radius;
  glBindFramebuffer(GL_FRAMEBUFFER, g.shadow_fbo);
  glViewport(0, 0, s.shadow_map_size, s.shadow_map_size);
  glDepthMask(GL_TRUE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_BLEND);
  const SplatPrograms& p = splat_programs(g, frame);
  draw_depth(g, frame, p.point_visibility, p.visibility, light, s.lights[0].direction,
             kShadowDepthOffset);
  std::swap(g.casters, g.drawn);
  g.shadow_written = written_rect(frame, light, g.casters);

  const glm::mat4 to_texture =
      glm::translate(glm::mat4(1), glm::vec3(0.5f)) * glm::scale(glm::mat4(1), glm::vec3(0.5f));
  const float texel_world = 2 * r / static_cast<float>(s.shadow_map_size);
  for (GLuint shade :
       {g.shade[kShadeFull], g.shade[kShadeFullOutline], g.shade[kShadeGroundShadowed]}) {
    if (shade == 0) continue;
    set(shade, "u_eye_to_shadow", to_texture * light.proj * light.view * glm::inverse(cam.view));
    set(shade, "u_shadow_texel", 1.0f / static_cast<float>(s.shadow_map_size));
    set(shade, "u_shadow_normal_offset", 1.5f * texel_world);
    set(shade, "u_shadow_bias", 1.5f * texel_world / (2 * r));
  }
  return {true, light, 1.5f * texel_world, texel_world, splats_only(frame) ? &g.casters : nullptr};
}

// Clears `r` of the bound framebuffer's attachments (`depth_only`: its depth), the whole of
// them at once where `r` is most of `whole`: a scissored clear is a drawn quad in Mesa, a few
// times the cost per pixel of llvmpipe's whole-tile clears.
void clear_rect(const PixelRect& r, const PixelRect& whole, bool depth_only) {
  if (r.empty()) return;
  const bool scissored = 2 * r.area() < whole.area();
  if (scissored) {
    glEnable(GL_SCISSOR_TEST);
    glScissor(r.x0, r.y0, r.x1 - r.x0, r.y1 - r.y0);
  }
  // One clear of every attachment: scissored, one quad for all of them.
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);  // clears obey the masks
  glDepthMask(GL_TRUE);
  glClearColor(0, 0, 0, 0);
  glClearDepth(1);
  glClear(depth_only ? GL_DEPTH_BUFFER_BIT : GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
}

// Clears what the last frame wrote of the accumulation targets (and of the shadow map, with
// shadows; an empty frame leaves it cleared: no shadows), then flushes: llvmpipe's threads
// clear while this thread computes the bounds, culls and uploads. Everything else is still
// at its clear value.
void clear_targets(Gl& g, const RenderSettings& s) {
  glBindFramebuffer(GL_FRAMEBUFFER, g.accum_fbo);
  clear_rect(g.accum_written, {0, 0, g.width, g.height}, false);
  g.accum_written = {};
  if (s.shadows) {
    glBindFramebuffer(GL_FRAMEBUFFER, g.shadow_fbo);
    clear_rect(g.shadow_written, {0, 0, s.shadow_map_size, s.shadow_map_size}, true);
    g.shadow_written = {};
  }
  glFlush();
}

// Pass 1: visibility, the depth of the splats pushed back by ε into the cleared targets; leaves
// the culled chunks for pass 2.
void visibility_pass(Gl& g, const SplatFrame& frame, const View& cam, const glm::vec3& eye) {
  glBindFramebuffer(GL_FRAMEBUFFER, g.accum_fbo);
  glViewport(0, 0, g.width, g.height);
  glDepthMask(GL_TRUE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_BLEND);
  glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  const SplatPrograms& p = splat_programs(g, frame);
  draw_depth(g, frame, p.point_visibility, p.visibility, cam, eye, kDepthOffset);
  g.accum_written = written_rect(frame, cam, g.drawn);
}

// Pass 2: attributes, blended within ε of the front surface: the chunks' points, then their
// quads, in the frame's order (the sums' rounding depends on it), then spheres and triangles.
void attribute_pass(const Gl& g, const SplatFrame& frame, const View& cam) {
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glDepthMask(GL_FALSE);
  glDepthFunc(GL_LEQUAL);
  glEnable(GL_BLEND);
  glBlendEquation(GL_FUNC_ADD);
  glBlendFunc(GL_ONE, GL_ONE);
  const SplatPrograms& p = splat_programs(g, frame);
  set_splat_view(p.point_attribute, p.attribute, cam, 0.0f);
  glBindVertexArray(g.splat_vao);
  for (size_t k = 0; k < g.used_chunks; ++k) {
    bind_chunk(g.chunks[k]);
    draw_points(g.chunks[k], p.point_attribute);
    glFlush();
  }
  for (size_t k = 0; k < g.used_chunks; ++k) {
    bind_chunk(g.chunks[k]);
    draw_quads(g.chunks[k], p.attribute);
  }
  draw_shapes(g, frame, cam);
}

// The ground plane of `s` as a disc under the frame's bounds (disabled without ground).
GroundDisc ground_disc(const RenderSettings& s, const Bounds& bounds) {
  GroundDisc ground;
  if (!s.ground) return ground;
  ground.enabled = true;
  ground.normal = glm::normalize(s.ground_normal);
  ground.point = s.ground_point;
  ground.center =
      bounds.empty
          ? s.ground_point
          : bounds.center - ground.normal * glm::dot(bounds.center - s.ground_point, ground.normal);
  ground.radius = kGroundRadiusScale * (bounds.empty ? 1.0f : bounds.radius);
  return ground;
}

// The shading variants' per-frame uniforms: lights and ground in the eye space of `cam`.
void set_shading_uniforms(const Gl& g, const RenderSettings& s, const View& cam,
                          const GroundDisc& ground) {
  const glm::mat3 to_eye(cam.view);
  std::vector<glm::vec3> light_to(s.lights.size()), radiance(s.lights.size());
  for (size_t i = 0; i < s.lights.size(); ++i) {
    light_to[i] = glm::normalize(to_eye * -s.lights[i].direction);
    radiance[i] = s.lights[i].color * s.lights[i].intensity;
  }
  const auto light_count = static_cast<GLsizei>(s.lights.size());
  for (GLuint p : g.shade) {
    if (p == 0) continue;
    set(p, "u_inv_proj", glm::inverse(cam.proj));
    glProgramUniform3fv(p, loc(p, "u_light_to"), light_count, glm::value_ptr(light_to[0]));
    glProgramUniform3fv(p, loc(p, "u_light_radiance"), light_count, glm::value_ptr(radiance[0]));
    if (s.ground) {
      set(p, "u_ground_point", glm::vec3(cam.view * glm::vec4(ground.point, 1)));
      set(p, "u_ground_normal", glm::normalize(to_eye * ground.normal));
      set(p, "u_ground_center", glm::vec3(cam.view * glm::vec4(ground.center, 1)));
      set(p, "u_ground_radius", ground.radius);
    }
  }
}

long area(const std::vector<PixelRect>& rects) {
  long sum = 0;
  for (const PixelRect& r : rects) sum += r.area();
  return sum;
}

// Pass 3: normalization and deferred shading into the output target, each region of the
// screen with the cheapest shading variant that gives the same pixels there; returns how many
// pixels each variant drew.
ShadedPixels shade_pass(const Gl& g, const SplatFrame& frame, const RenderSettings& s,
                        const View& cam, const Bounds& bounds, const ShadowFootprint& footprint) {
  glBindFramebuffer(GL_FRAMEBUFFER, g.output_fbo);
  glDisable(GL_BLEND);
  glDisable(GL_DEPTH_TEST);
  const GroundDisc ground = ground_disc(s, bounds);
  set_shading_uniforms(g, s, cam, ground);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, g.color_sum);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, g.normal_sum);
  glActiveTexture(GL_TEXTURE2);
  glBindTexture(GL_TEXTURE_2D, g.shadow_map);
  // The splats the camera drew (visibility_pass) bound the pixels they shade, unless the
  // frame has spheres or triangles.
  ShadingRegions regions = shading_regions(cam, bounds, kPrefilterPx, ground, footprint,
                                           splats_only(frame) ? &g.drawn : nullptr,
                                           s.edge_antialiasing ? &g.drawn : nullptr);
  if (!s.shading_regions) {  // the full variant everywhere
    regions = {};
    (s.edge_antialiasing ? regions.shadowed_outline
                         : regions.shadowed) = {{0, 0, g.width, g.height}};
  }
  // Every region's rectangles as two triangles each, in one buffer; one draw per variant.
  const std::array<std::pair<GLuint, const std::vector<PixelRect>*>, kShadings> variants = {
      {{g.shade[kShadeFullOutline], &regions.shadowed_outline},
       {g.shade[kShadeLitOutline], &regions.lit_outline},
       {g.shade[kShadeFull], &regions.shadowed},
       {g.shade[kShadeLit], &regions.lit},
       {g.shade[kShadeGroundShadowed], &regions.ground_shadowed},
       {g.shade[kShadeGround], &regions.ground},
       {g.shade[kShadeInnerGround], &regions.inner_ground},
       {g.shade[kShadeBackground], &regions.background}}};
  std::vector<glm::vec2> corners;
  for (const auto& [program, rects] : variants)
    for (const PixelRect& r : *rects) {
      const glm::vec2 a(r.x0, r.y0), b(r.x1, r.y1);
      for (const glm::vec2& c : {a, glm::vec2(b.x, a.y), glm::vec2(a.x, b.y), glm::vec2(a.x, b.y),
                                 glm::vec2(b.x, a.y), b})
        corners.push_back(c);
    }
  glBindVertexArray(g.region_vao);
  glBindBuffer(GL_ARRAY_BUFFER, g.region_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(corners.size() * sizeof(glm::vec2)),
               corners.data(), GL_STREAM_DRAW);
  GLint first = 0;
  for (const auto& [program, rects] : variants) {
    if (rects->empty()) continue;
    PBA_CHECK(program != 0);
    const auto count = static_cast<GLsizei>(6 * rects->size());
    glUseProgram(program);
    glDrawArrays(GL_TRIANGLES, first, count);
    first += count;
  }
  return {area(regions.shadowed) + area(regions.shadowed_outline),
          area(regions.lit) + area(regions.lit_outline),
          area(regions.ground_shadowed),
          area(regions.ground),
          area(regions.inner_ground),
          area(regions.background),
          area(regions.shadowed_outline) + area(regions.lit_outline)};
}

}  // namespace

Image SplatRenderer::render(const SplatFrame& frame, const Camera& camera) {
  check_frame(frame, camera);
  context_->make_current();
  Gl& g = *gl_;
  const RenderSettings& s = settings_;
  times_ = PassTimes{};
  const auto frame_start = Clock::now();
  auto t = frame_start;
  // Per-pass times need a glFinish after each pass, which stops llvmpipe from binning one
  // pass while its threads still rasterize the previous one; so only when asked for.
  auto end_pass = [&](double& slot) {
    if (!s.time_passes) return;
    glFinish();
    slot = ms_since(t);
  };

  if (!frame.clips.empty() && g.splats[1].visibility == 0)
    g.splats[1] = make_splat_programs(s, true);
  clear_targets(g, s);
  upload_shapes(g, frame);
  const Bounds bounds = frame_bounds(frame);
  const View cam = camera_view(camera, bounds, g.width, g.height);
  end_pass(times_.upload);

  ShadowFootprint footprint;
  if (s.shadows && !bounds.empty) {
    footprint = shadow_pass(g, frame, s, bounds, cam);
    end_pass(times_.shadow);
  }
  visibility_pass(g, frame, cam, camera.position);
  end_pass(times_.visibility);
  attribute_pass(g, frame, cam);
  end_pass(times_.attribute);
  shaded_ = shade_pass(g, frame, s, cam, bounds, footprint);
  end_pass(times_.shade);

  // Read back; GL rows run bottom-up, Image rows top-down.
  glBindFramebuffer(GL_READ_FRAMEBUFFER, g.output_fbo);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glReadPixels(0, 0, g.width, g.height, GL_RGBA, GL_UNSIGNED_BYTE, g.pixels.data());
  gl::check("SplatRenderer::render");
  Image image = downsample_bottom_up(g.pixels.data(), g.width, g.height, g.scale);
  if (s.time_passes) times_.readback = ms_since(t);
  times_.total = std::chrono::duration<double, std::milli>(Clock::now() - frame_start).count();
  return image;
}

}  // namespace pba
