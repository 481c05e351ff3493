// Small GL helpers: error checks and shader programs that throw InternalError with the log.
// Only included by render/*.cpp (it pulls in the GL headers).
#pragma once

#include <GL/gl.h>
#include <GL/glext.h>

#include <string>
#include <vector>

namespace pba::gl {

// Throws InternalError naming `where` when glGetError reports anything.
void check(const char* where);

// A linked program from (stage, source name) pairs; sources come from shader_source(dir, name).
// `defines` (lines of "#define NAME VALUE") go right after each source's #version line.
struct StageSource {
  GLenum stage;
  std::string name;
};
GLuint make_program(const std::string& shader_dir, const std::vector<StageSource>& stages,
                    const std::string& defines = "");

// The 2D texture the renderer uses for render targets (nearest filtering, clamped).
GLuint make_texture(GLenum internal_format, int width, int height);

// Throws InternalError unless the bound draw framebuffer is complete.
void check_framebuffer(const char* what);

}  // namespace pba::gl
