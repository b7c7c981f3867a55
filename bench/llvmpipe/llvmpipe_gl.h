// llvmpipe_gl.h: the GL helpers the llvmpipe references share (llvmpipe_frame.cpp, llvmpipe_passes.cpp).
//
// Models: compiling a GLSL shader on the current OSMesa context, its log in the error where it does
// not compile. Ignores: program linking (each reference links its own, with its own attributes).
#pragma once

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/gl.h>
#include <GL/glext.h>

#include <stdexcept>
#include <string>

namespace mtp::bench {

// Compiles `source` as a shader of `kind`; throws std::runtime_error with the compiler's log, naming
// `what` (e.g. "a pass shader"), where it does not compile.
inline GLuint compile_shader(GLenum kind, const char* source, const char* what) {
  const GLuint s = glCreateShader(kind);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("llvmpipe: ") + what + " does not compile: " + log);
  }
  return s;
}

}  // namespace mtp::bench
