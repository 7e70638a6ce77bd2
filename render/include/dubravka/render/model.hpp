#pragma once
// A glTF 2.0 character as plain CPU data: node hierarchy, skinned meshes (up to four influences per vertex,
// weights renormalised), morph targets kept sparse (dense ones are sparsified on load), materials with base
// colour and normal maps, decoded textures. Loading checks every index and byte range, so a bad, truncated or
// hostile file gives a LoadError naming the problem and never a crash.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace dubravka::render {

class LoadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Node {
  std::string name;
  int parent = -1;
  std::vector<int> children;
  // Rest transform (TRS; a node given as a matrix is decomposed on load).
  glm::vec3 translation{0.0f};
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
  glm::vec3 scale{1.0f};
  int mesh = -1;
  int skin = -1;
};

struct Skin {
  std::string name;
  std::vector<int> joints;                // node indices
  std::vector<glm::mat4> inverse_bind;    // one per joint
};

struct Image {
  std::string name;
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4, first row at the top
};

struct Texture {
  int image = -1;
  bool repeat_s = true, repeat_t = true;
  bool mirror_s = false, mirror_t = false;
  bool nearest = false;  // magnification filter
};

enum class AlphaMode { Opaque, Mask, Blend };

struct Material {
  std::string name;
  glm::vec4 base_color{1.0f};
  int base_color_texture = -1;  // index into Model::textures
  int normal_texture = -1;
  float normal_scale = 1.0f;
  float metallic = 1.0f;
  float roughness = 1.0f;
  glm::vec3 emissive{0.0f};
  bool double_sided = false;
  AlphaMode alpha_mode = AlphaMode::Opaque;
  float alpha_cutoff = 0.5f;
};

// A morph target's POSITION deltas for the vertices it moves (sorted vertex indices).
struct MorphTarget {
  std::string name;
  std::vector<std::uint32_t> vertices;
  std::vector<glm::vec3> deltas;
};

// A coarser triangle list over a primitive's own vertices (see Primitive::lods).
struct Lod {
  std::vector<std::uint32_t> indices;
  float error_m = 0.0f;  // largest deviation from the full mesh in the rest pose, metres
  // The morphing triangles simplified too: for the shadow map only (a shadow does not show a viseme).
  bool shadow_only = false;
};

struct Primitive {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<glm::vec4> tangents;   // xyz + handedness; computed when the file has none and a normal map is used
  std::vector<glm::vec2> uvs;
  std::vector<glm::u16vec4> joints;  // indices into the skin's joint list; empty when not skinned
  std::vector<glm::vec4> weights;    // sum to 1
  std::vector<std::uint32_t> indices;  // triangle list
  int material = -1;
  std::vector<MorphTarget> targets;
  glm::vec3 min{0.0f}, max{0.0f};
  // Coarser versions for distant views, finest first (empty when the loader was asked for none).
  std::vector<Lod> lods;
};

struct Mesh {
  std::string name;
  std::vector<Primitive> primitives;
  std::vector<std::string> target_names;  // extras.targetNames; "target<N>" when absent
};

struct Model {
  std::string source;  // file name, for messages
  std::vector<Node> nodes;
  std::vector<int> roots;       // the default scene's root nodes
  std::vector<int> order;       // every node reachable from roots, parents before children
  std::vector<Mesh> meshes;
  std::vector<Skin> skins;
  std::vector<Material> materials;
  std::vector<Texture> textures;
  std::vector<Image> images;
  std::vector<std::string> warnings;
  // Bounds of the whole character in its rest pose, in model space (metres, y up).
  glm::vec3 rest_min{0.0f}, rest_max{0.0f};
  // Per node: the box (in the node's own rest frame) around the vertices that follow it most as a joint;
  // min > max for nodes that move no vertex. Placed by the posed joints, these boxes bound the posed character.
  struct JointBox {
    glm::vec3 min{1e30f}, max{-1e30f};
    bool empty() const { return min.x > max.x; }
  };
  std::vector<JointBox> joint_boxes;

  // Node index by name (the first node of that name), or -1.
  int find_node(std::string_view name) const;
  // For each morph target name, the (mesh, target) pairs that carry it.
  std::unordered_map<std::string, std::vector<std::pair<int, int>>> morph_index;
  std::unordered_map<std::string, int> node_index;

  std::size_t vertex_count() const;
  std::size_t triangle_count() const;
};

struct LoadOptions {
  // Decode images (false: materials keep their texture indices but images stay empty; for tools and fuzzing).
  bool decode_images = true;
  // Build levels of detail (Primitive::lods) for faster drawing from afar.
  bool build_lods = true;
};

// Extensions the loader understands; any other name in extensionsRequired is an error.
std::span<const std::string_view> supported_extensions();

// Loads a .glb or .gltf file. Throws LoadError naming the file and the problem.
Model load_model(const std::filesystem::path& path, const LoadOptions& options = {});
// Loads a .glb held in memory (name is used in messages).
Model load_model_from_memory(std::span<const std::uint8_t> bytes, const std::string& name,
                             const LoadOptions& options = {});

}  // namespace dubravka::render
