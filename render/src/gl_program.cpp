#include "gl_program.hpp"

#include <stdexcept>

namespace dubravka::render {
namespace {

GLuint compile(GLenum type, const std::string& source, const char* what) {
  GLuint s = glCreateShader(type);
  const char* src = source.c_str();
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    glDeleteShader(s);
    throw std::runtime_error(std::string("render: the ") + what + " shader does not compile: " + log);
  }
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
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    glDeleteProgram(p);
    throw std::runtime_error(std::string("render: the ") + what + " program does not link: " + log);
  }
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
