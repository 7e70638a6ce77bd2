// 2D overlay: one batch of coloured triangles, then one textured quad per label (OpenCV-rasterised masks).
#include "dubravka/render/overlay.hpp"

#include <epoxy/gl.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "gl_texture.hpp"

namespace dubravka::render {
namespace {

constexpr const char* kVertex = R"(#version 330 core
layout(location = 0) in vec2 a_pixel;
layout(location = 1) in vec2 a_uv;
layout(location = 2) in vec4 a_color;
uniform vec2 u_size;
out vec2 v_uv;
out vec4 v_color;
void main() {
  v_uv = a_uv;
  v_color = a_color;
  gl_Position = vec4(2.0 * a_pixel.x / u_size.x - 1.0, 1.0 - 2.0 * a_pixel.y / u_size.y, 0.0, 1.0);
}
)";

constexpr const char* kFragment = R"(#version 330 core
in vec2 v_uv;
in vec4 v_color;
uniform bool u_textured;
uniform sampler2D u_mask;
out vec4 o_color;
void main() {
  float a = u_textured ? texture(u_mask, v_uv).r : 1.0;
  o_color = vec4(v_color.rgb, v_color.a * a);
}
)";

GLuint compile(GLenum type, const char* source) {
  GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024] = {};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    glDeleteShader(s);
    throw std::runtime_error(std::string("render: the overlay shader does not compile: ") + log);
  }
  return s;
}

struct Vertex {
  glm::vec2 pixel, uv;
  glm::vec4 color;
};

struct Label {
  GLuint texture = 0;
  int width = 0, height = 0;  // of the mask, pixels
  int top = 0;                // rows above the cap line (the mask has a margin for descenders)
  std::uint64_t used = 0;     // the draw it was last queued for
};

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

// OpenCV's font scale for a cap height in pixels (about 22 px at scale 1).
double font_scale(float height) { return std::max(0.2, double(height) / 22.0); }

}  // namespace

struct Overlay::Impl {
  GLuint program = 0, vao = 0, vbo = 0;
  GLint size_uniform = -1, textured_uniform = -1, mask_uniform = -1;
  std::vector<Vertex> shapes;
  struct QueuedText {
    const Label* label;
    float x, y;
    glm::vec4 color;
  };
  std::vector<QueuedText> texts;
  std::map<std::pair<std::string, int>, Label> labels;
  std::uint64_t draws = 0;
  // Labels not drawn for this many draws are dropped: text that changes (a clock, a health report)
  // would otherwise keep a texture per value for as long as the window is open.
  static constexpr std::uint64_t kForgetAfter = 600;

  const Label& label(const std::string& text, float height) {
    int h = std::max(4, int(std::lround(height)));
    auto key = std::make_pair(text, h);
    auto it = labels.find(key);
    if (it != labels.end()) {
      it->second.used = draws;
      return it->second;
    }
    int baseline = 0;
    double scale = font_scale(float(h));
    int thickness = h >= 16 ? 2 : 1;
    cv::Size size = cv::getTextSize(text, kFont, scale, thickness, &baseline);
    Label l;
    l.top = 2;
    l.width = size.width + 4;
    l.height = size.height + baseline + 4;
    cv::Mat mask(l.height, l.width, CV_8UC1, cv::Scalar(0));
    cv::putText(mask, text, {2, 2 + size.height}, kFont, scale, cv::Scalar(255), thickness, cv::LINE_AA);
    glGenTextures(1, &l.texture);
    glBindTexture(GL_TEXTURE_2D, l.texture);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, l.width, l.height, 0, GL_RED, GL_UNSIGNED_BYTE, mask.data);
    set_unmipmapped_clamped_sampling(GL_NEAREST);
    l.used = draws;
    return labels.emplace(key, l).first->second;
  }
};

Overlay::Overlay() : impl_(std::make_unique<Impl>()) {
  GLuint v = compile(GL_VERTEX_SHADER, kVertex), f = compile(GL_FRAGMENT_SHADER, kFragment);
  impl_->program = glCreateProgram();
  glAttachShader(impl_->program, v);
  glAttachShader(impl_->program, f);
  glLinkProgram(impl_->program);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(impl_->program, GL_LINK_STATUS, &ok);
  if (!ok) throw std::runtime_error("render: the overlay program does not link");
  impl_->size_uniform = glGetUniformLocation(impl_->program, "u_size");
  impl_->textured_uniform = glGetUniformLocation(impl_->program, "u_textured");
  impl_->mask_uniform = glGetUniformLocation(impl_->program, "u_mask");
  glGenVertexArrays(1, &impl_->vao);
  glGenBuffers(1, &impl_->vbo);
  glBindVertexArray(impl_->vao);
  glBindBuffer(GL_ARRAY_BUFFER, impl_->vbo);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, pixel)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, uv)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, color)));
  glBindVertexArray(0);
}

Overlay::~Overlay() {
  for (auto& [key, l] : impl_->labels) glDeleteTextures(1, &l.texture);
  glDeleteBuffers(1, &impl_->vbo);
  glDeleteVertexArrays(1, &impl_->vao);
  glDeleteProgram(impl_->program);
}

void Overlay::rect(float x, float y, float w, float h, const glm::vec4& c) {
  triangle({x, y}, {x + w, y}, {x + w, y + h}, c);
  triangle({x, y}, {x + w, y + h}, {x, y + h}, c);
}

void Overlay::triangle(glm::vec2 a, glm::vec2 b, glm::vec2 c, const glm::vec4& rgba) {
  for (glm::vec2 p : {a, b, c}) impl_->shapes.push_back({p, glm::vec2(0.0f), rgba});
}

void Overlay::text(const std::string& text, float x, float y, float height, const glm::vec4& rgba) {
  if (text.empty()) return;
  impl_->texts.push_back({&impl_->label(text, height), x, y, rgba});
}

float Overlay::text_width(const std::string& text, float height) {
  int baseline = 0;
  return float(cv::getTextSize(text, kFont, font_scale(height), height >= 16 ? 2 : 1, &baseline).width);
}

void Overlay::draw(unsigned framebuffer, int width, int height) {
  Impl& m = *impl_;
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
  glViewport(0, 0, width, height);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glUseProgram(m.program);
  glUniform2f(m.size_uniform, float(width), float(height));
  glUniform1i(m.mask_uniform, 0);
  glBindVertexArray(m.vao);
  glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
  // Shapes and every label's quad in one upload: re-specifying the buffer between draws that still use
  // it made llvmpipe finish the frame so far at each label (the strip cost 1.7 ms a frame that way).
  const std::size_t shape_count = m.shapes.size();
  for (const auto& t : m.texts) {
    const Label& l = *t.label;
    float x0 = std::round(t.x) - 2, y0 = std::round(t.y) - float(l.top);
    float x1 = x0 + float(l.width), y1 = y0 + float(l.height);
    m.shapes.insert(m.shapes.end(), {{{x0, y0}, {0, 0}, t.color}, {{x1, y0}, {1, 0}, t.color}, {{x1, y1}, {1, 1}, t.color},
                           {{x0, y0}, {0, 0}, t.color}, {{x1, y1}, {1, 1}, t.color}, {{x0, y1}, {0, 1}, t.color}});
  }
  if (!m.shapes.empty()) glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(m.shapes.size() * sizeof(Vertex)), m.shapes.data(), GL_STREAM_DRAW);
  if (shape_count > 0) {
    glUniform1i(m.textured_uniform, 0);
    glDrawArrays(GL_TRIANGLES, 0, GLsizei(shape_count));
  }
  glUniform1i(m.textured_uniform, 1);
  glActiveTexture(GL_TEXTURE0);
  GLint first = GLint(shape_count);
  for (const auto& t : m.texts) {
    glBindTexture(GL_TEXTURE_2D, t.label->texture);
    glDrawArrays(GL_TRIANGLES, first, 6);
    first += 6;
  }
  glBindVertexArray(0);
  glDisable(GL_BLEND);
  m.shapes.clear();
  m.texts.clear();
  if (++m.draws % 64 == 0)
    for (auto it = m.labels.begin(); it != m.labels.end();) {
      if (m.draws - it->second.used <= Impl::kForgetAfter) {
        ++it;
        continue;
      }
      glDeleteTextures(1, &it->second.texture);
      it = m.labels.erase(it);
    }
}

}  // namespace dubravka::render
