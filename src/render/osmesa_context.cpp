// OSMesa backend of GlContext. Attributes as measured in rendering.md §0: core profile,
// 3.3 requested (Mesa answers with 4.5). The OSMesa colour buffer is a 1×1 dummy: all
// drawing goes into the renderer's own FBOs.
#include <GL/osmesa.h>

#include <array>
#include <cstdint>
#include <cstdlib>

#include "render/gl_context.h"
#include "util/error.h"

namespace pba {
namespace {

// llvmpipe's rasterizer threads when LP_NUM_THREADS is unset (llvmpipe's own default is the
// core count). More threads than the 2 cores measured faster (docs/performance.md): the GL
// thread competes with them, and smaller shares balance better. The images do not depend on
// it (tests/render/render_threads_test.cpp).
constexpr const char* kDefaultLlvmpipeThreads = "4";

class OsMesaContext : public GlContext {
 public:
  OsMesaContext() {
    // llvmpipe reads it once, when the first context creates its screen.
    setenv("LP_NUM_THREADS", kDefaultLlvmpipeThreads, 0);
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           3,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           3,
                           0};
    context_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!context_) throw InternalError("OSMesaCreateContextAttribs failed (core profile 3.3+)");
    make_current();
  }
  ~OsMesaContext() override { OSMesaDestroyContext(context_); }
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;

  void make_current() override {
    if (OSMesaGetCurrentContext() == context_) return;
    if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, 1, 1))
      throw InternalError("OSMesaMakeCurrent failed");
  }

 private:
  OSMesaContext context_ = nullptr;
  alignas(4) std::array<std::uint8_t, 4> buffer_{};
};

}  // namespace

std::unique_ptr<GlContext> make_osmesa_context() {
  return std::make_unique<OsMesaContext>();
}

}  // namespace pba
