#pragma once
// The OpenGL 3.3 core renderer: characters (GPU skinning, sparse morph targets applied on the CPU for the
// non-zero weights only, base colour and normal maps) in a kiosk scene (a paved terrace and a Dubrovnik
// backdrop or a procedural sky), lit by a key light with a soft shadow map, fill, rim and sky light, with
// FXAA or multisample anti-aliasing; distant characters are drawn at a coarser level of detail and the
// static background is cached. It draws into whatever framebuffer it is given, so the window and the
// offscreen back end share this one drawing path. Needs a current OpenGL 3.3 core context (context.hpp).
#include <chrono>
#include <memory>
#include <vector>

#include <glm/glm.hpp>
#include <opencv2/core.hpp>

#include "dubravka/core/pose.hpp"
#include "dubravka/render/camera.hpp"
#include "dubravka/render/model.hpp"

namespace dubravka::render {

struct Lighting {
  float level = 1.0f;                            // scales every light (0 = dark room, 1 = normal, 2 = bright)
  glm::vec3 key_direction{-0.45f, 0.85f, 0.75f}; // towards the key light, world space
  glm::vec3 key_color{1.0f, 0.94f, 0.86f};
  float key = 3.0f;
  float fill = 0.55f;   // from the camera's right
  float rim = 1.6f;     // from behind
  float ambient = 0.55f;
  bool shadows = true;
  float exposure = 1.0f;
};

enum class BackdropMode {
  Panorama,  // the image covers directions (the camera sees the part it looks at); horizon at `horizon`
  Screen,    // the image fills the frame whatever the camera (a background plate, e.g. a room photo)
};

struct Backdrop {
  cv::Mat image;  // BGR or BGRA, 8 bit; empty: the procedural sky and sea
  BackdropMode mode = BackdropMode::Panorama;
  float horizontal_fov_deg = 110.0f;  // Panorama: the angle the image's width spans
  float horizon = 0.62f;              // Panorama: where elevation 0 lies, from the top (0..1)
  // Panorama: extra blur when the camera's field is narrow (a shallow depth of field); 0 turns it off.
  float depth_of_field = 1.0f;
};

struct SceneOptions {
  bool ground = true;              // the paved terrace under the characters
  float ground_radius = 5.0f;      // metres; fades out into the backdrop
};

struct RendererOptions {
  // Multisample anti-aliasing samples; 0 or 1: none, and `fxaa` smooths the characters' edges instead (on
  // llvmpipe 4x multisampling costs about as much as drawing the rest of the frame, FXAA a few milliseconds).
  int msaa_samples = 0;
  bool fxaa = true;
  int shadow_map_size = 1024;  // fitted to the characters as the light sees them
  // false: no shadow map even when the lighting asks for shadows (the contact shadows under the characters
  // stay); see quality.hpp.
  bool shadow_map = true;
  // Levels of detail: the coarsest one whose error stays under this many pixels is drawn (0: always full).
  float lod_pixel_error = 0.5f;
  // The same for the shadow map, in its texels.
  float lod_shadow_texels = 1.0f;
  // Keep the backdrop and terrace of the last frame and redraw only where the characters shade the ground
  // (the picture is the same; false draws everything every frame).
  bool cache_background = true;
  // The scene is drawn at this fraction of the output size and scaled up bilinearly when copied out
  // (0.5: a quarter of the pixels to shade). For software rendering (llvmpipe), where a frame's time is
  // almost all fragment work; FXAA is skipped when scaled (the scale-up softens the edges instead).
  float render_scale = 1.0f;
};

struct FrameStats {
  double cpu_ms = 0;      // CPU time in render() outside the driver's own work (pose evaluation, morphs, uniforms)
  double submit_ms = 0;   // time spent issuing GL calls (includes driver time)
  std::size_t morph_vertices = 0;  // sparse morph deltas applied this frame
  std::size_t triangles = 0;
  int background_draws = 0;      // 1 when the static background was (re)drawn this frame
  std::size_t ground_pixels = 0; // pixels of terrace and backdrop drawn this frame around the characters
  std::size_t smoothed_pixels = 0;  // pixels FXAA went over
};

class Renderer {
 public:
  explicit Renderer(const RendererOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Adds a character (drawn in its rest pose until set_pose); returns its id.
  int add_character(std::shared_ptr<const Model> model);
  void set_pose(int id, const CharacterPose& pose);
  void set_visible(int id, bool visible);
  const Model& model(int id) const;
  const CharacterPose& pose(int id) const;

  void set_camera(const Camera& camera);
  const Camera& camera() const;
  void set_lighting(const Lighting& lighting);
  const Lighting& lighting() const;
  void set_backdrop(const Backdrop& backdrop);
  void set_scene(const SceneOptions& scene);

  // Draws one frame into `framebuffer` (0 = the window's) of the given size.
  void render(unsigned framebuffer, int width, int height);
  const FrameStats& last_stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Reads a framebuffer's colour into a BGR image (top row first).
cv::Mat read_framebuffer(unsigned framebuffer, int width, int height);

}  // namespace dubravka::render
