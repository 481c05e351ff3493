#include "render/gl_util.h"

#include <cstdio>

#include "render/shader_source.h"
#include "util/error.h"

namespace pba::gl {

void check(const char* where) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) {
    char code[16];
    std::snprintf(code, sizeof code, "0x%04x", static_cast<unsigned>(e));
    throw InternalError(std::string("GL error ") + code + " at " + where);
  }
}

namespace {

std::string shader_log(GLuint shader) {
  GLint length = 0;
  glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
  std::string log(static_cast<size_t>(length > 0 ? length : 1), '\0');
  glGetShaderInfoLog(shader, length, nullptr, log.data());
  return log;
}

std::string program_log(GLuint program) {
  GLint length = 0;
  glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
  std::string log(static_cast<size_t>(length > 0 ? length : 1), '\0');
  glGetProgramInfoLog(program, length, nullptr, log.data());
  return log;
}

}  // namespace

GLuint make_program(const std::string& shader_dir, const std::vector<StageSource>& stages,
                    const std::string& defines) {
  const GLuint program = glCreateProgram();
  std::vector<GLuint> shaders;
  std::string names;
  for (const auto& s : stages) {
    std::string source = shader_source(shader_dir, s.name);
    if (!defines.empty()) {
      const size_t eol = source.find('\n');
      source.insert(eol == std::string::npos ? source.size() : eol + 1, defines);
    }
    const char* text = source.c_str();
    const GLuint shader = glCreateShader(s.stage);
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    GLint ok = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      const std::string log = shader_log(shader);
      glDeleteShader(shader);
      for (GLuint other : shaders) glDeleteShader(other);
      glDeleteProgram(program);
      throw InternalError("compiling shader '" + s.name + "' failed:\n" + log);
    }
    glAttachShader(program, shader);
    shaders.push_back(shader);
    names += (names.empty() ? "" : " + ") + s.name;
  }
  glLinkProgram(program);
  for (GLuint shader : shaders) glDeleteShader(shader);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    const std::string log = program_log(program);
    glDeleteProgram(program);
    throw InternalError("linking program " + names + " failed:\n" + log);
  }
  check(("make_program " + names).c_str());
  return program;
}

GLuint make_texture(GLenum internal_format, int width, int height) {
  GLuint texture = 0;
  glGenTextures(1, &texture);
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexStorage2D(GL_TEXTURE_2D, 1, internal_format, width, height);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  check("make_texture");
  return texture;
}

void check_framebuffer(const char* what) {
  const GLenum status = glCheckFramebufferStatus(GL_DRAW_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    char code[16];
    std::snprintf(code, sizeof code, "0x%04x", static_cast<unsigned>(status));
    throw InternalError(std::string("framebuffer '") + what + "' incomplete: " + code);
  }
}

}  // namespace pba::gl
