// The GL context a renderer draws with. All drawing goes into framebuffer objects, so a backend
// only has to provide a current core-profile 4.5 context (OSMesa now; EGL could be added).
#pragma once

#include <memory>

namespace pba {

class GlContext {
 public:
  virtual ~GlContext() = default;
  // Makes this context current in the calling thread (cheap when it already is).
  virtual void make_current() = 0;
};

// The default backend: Mesa OSMesa (llvmpipe), core profile.
std::unique_ptr<GlContext> make_osmesa_context();

}  // namespace pba
