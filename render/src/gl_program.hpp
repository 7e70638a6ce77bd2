#pragma once
// A linked GLSL program with its uniform locations looked up once each.
#include <functional>
#include <map>
#include <string>

#include <epoxy/gl.h>

namespace dubravka::render {

class GlProgram {
 public:
  GlProgram() = default;
  // Throws std::runtime_error with the compiler's or linker's log, naming `what`.
  GlProgram(const std::string& vertex, const std::string& fragment, const char* what);
  GLint operator[](const char* name);
  GLuint id() const { return id_; }
  void destroy();

 private:
  GLuint id_ = 0;
  std::map<std::string, GLint, std::less<>> locations_;
};

}  // namespace dubravka::render
