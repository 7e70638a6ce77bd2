#include "gl_program.hpp"

#include <stdexcept>

namespace dubravka::render {
namespace {

// A shader's compile status or a program's link status: on failure the object is deleted and the
// driver's log thrown. The GL entry points are passed in (shaders and programs have their own).
template <typename GetStatus, typename GetLog, typename Delete>
void check(GLuint object, GLenum status, GetStatus get_status, GetLog get_log, Delete destroy, const std::string& failure) {
  GLint ok = 0;
  get_status(object, status, &ok);
  if (ok) return;
  char log[4096];
  get_log(object, sizeof log, nullptr, log);
  destroy(object);
  throw std::runtime_error(failure + log);
}

GLuint compile(GLenum type, const std::string& source, const char* what) {
  GLuint s = glCreateShader(type);
  const char* src = source.c_str();
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  check(s, GL_COMPILE_STATUS, glGetShaderiv, glGetShaderInfoLog, glDeleteShader, std::string("render: the ") + what + " shader does not compile: ");
  return s;
}

}  // namespace

GlProgram::GlProgram(const std::string& vertex, const std::string& fragment, const char* what) {
  GLuint v = compile(GL_VERTEX_SHADER, vertex, what), f = compile(GL_FRAGMENT_SHADER, fragment, what);
  GLuint p = glCreateProgram();
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  check(p, GL_LINK_STATUS, glGetProgramiv, glGetProgramInfoLog, glDeleteProgram, std::string("render: the ") + what + " program does not link: ");
  id_ = p;
}

GLint GlProgram::operator[](const char* name) {
  auto it = locations_.find(name);
  if (it != locations_.end()) return it->second;
  GLint l = glGetUniformLocation(id_, name);
  locations_.emplace(name, l);
  return l;
}

void GlProgram::destroy() {
  if (id_) glDeleteProgram(id_);
  id_ = 0;
}

}  // namespace dubravka::render
