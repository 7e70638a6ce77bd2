#pragma once
// A colour + depth framebuffer the renderer owns (RGBA8, DEPTH24_STENCIL8, optionally multisampled): the
// multisample scene buffer and the cached static background share these formats, so one blits into the other.
// Without multisampling the colour is a texture, so a post pass (FXAA) can read it.
namespace dubravka::render {

class SceneTarget {
 public:
  SceneTarget() = default;
  ~SceneTarget();
  SceneTarget(const SceneTarget&) = delete;
  SceneTarget& operator=(const SceneTarget&) = delete;

  // (Re)allocates when the size or sample count changed; returns true when it did (the contents are undefined).
  bool ensure(int width, int height, int samples);
  unsigned framebuffer() const { return fbo_; }
  unsigned color_texture() const { return color_tex_; }  // 0 when multisampled
  void release();

 private:
  unsigned fbo_ = 0, color_ = 0, color_tex_ = 0, depth_ = 0;
  int width_ = 0, height_ = 0, samples_ = 0;
};

}  // namespace dubravka::render
