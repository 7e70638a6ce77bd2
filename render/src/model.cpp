// glTF 2.0 loading: tinygltf parses, this file checks the container, images, materials, nodes and skins
// and converts to dubravka::render::Model (see model.hpp); accessors are read and checked in
// gltf_accessors.hpp, meshes and the rest-pose preparation (skins, morph names, bounds, LODs) in model_prepare.cpp.
#include "dubravka/render/model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <numeric>
#include <set>
#include <sstream>

#include <glm/gtc/type_ptr.hpp>
#include <glm/gtx/matrix_decompose.hpp>
#include <nlohmann/json.hpp>

#include "gltf.hpp"
#include "gltf_accessors.hpp"
#include "model_prepare.hpp"

namespace dubravka::render {
using namespace gltf_read;
namespace {

constexpr int kMaxImageSide = 8192;
constexpr std::size_t kMaxJoints = 256;          // the renderer's joint uniform block

constexpr std::array<std::string_view, 1> kSupported = {"KHR_materials_emissive_strength"};

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  return s;
}

std::uint32_t read_u32(const std::uint8_t* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;  // glTF is little-endian, as is every machine this runs on
}

// Checks the GLB container and returns its JSON chunk.
std::string_view glb_json(std::span<const std::uint8_t> bytes, const std::string& source) {
  if (bytes.size() < 12) fail(source, "not a glb file: " + std::to_string(bytes.size()) + " bytes, shorter than the 12-byte header");
  if (std::memcmp(bytes.data(), "glTF", 4) != 0) fail(source, "not a glb file: the first four bytes are not 'glTF'");
  std::uint32_t version = read_u32(bytes.data() + 4);
  if (version != 2) fail(source, "glb version " + std::to_string(version) + " is not supported (only glTF 2.0)");
  std::uint32_t length = read_u32(bytes.data() + 8);
  if (length > bytes.size())
    fail(source, "truncated glb: the header says " + std::to_string(length) + " bytes, the file has " +
                     std::to_string(bytes.size()));
  if (bytes.size() < 20) fail(source, "truncated glb: no JSON chunk");
  std::uint32_t json_length = read_u32(bytes.data() + 12);
  std::uint32_t json_type = read_u32(bytes.data() + 16);
  if (json_type != 0x4E4F534Au) fail(source, "bad glb: the first chunk is not JSON");
  if (std::uint64_t(json_length) + 20 > length)
    fail(source, "truncated glb: the JSON chunk says " + std::to_string(json_length) + " bytes, only " +
                     std::to_string(length - 20) + " follow");
  std::uint64_t next = 20 + std::uint64_t(json_length);
  if (next + 8 <= length) {
    std::uint32_t bin_length = read_u32(bytes.data() + next);
    std::uint32_t bin_type = read_u32(bytes.data() + next + 4);
    if (bin_type == 0x004E4942u && next + 8 + bin_length > length)
      fail(source, "truncated glb: the binary chunk says " + std::to_string(bin_length) + " bytes, only " +
                       std::to_string(length - next - 8) + " follow");
  }
  return {reinterpret_cast<const char*>(bytes.data()) + 20, json_length};
}

// extensionsRequired that this loader does not support are an error; unsupported extensionsUsed a warning.
void check_extensions(std::string_view json_text, const std::string& source, std::vector<std::string>& warnings) {
  nlohmann::json j = nlohmann::json::parse(json_text.begin(), json_text.end(), nullptr, false);
  if (j.is_discarded()) fail(source, "the glTF JSON does not parse");
  if (!j.is_object()) fail(source, "the glTF JSON is not an object");
  auto unsupported = [&](const char* key) {
    std::vector<std::string> out;
    auto it = j.find(key);
    if (it == j.end() || !it->is_array()) return out;
    for (const auto& e : *it) {
      if (!e.is_string()) continue;
      auto name = e.get<std::string>();
      if (std::find(kSupported.begin(), kSupported.end(), name) == kSupported.end()) out.push_back(name);
    }
    return out;
  };
  auto join = [](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& e : v) s += (s.empty() ? "" : ", ") + e;
    return s;
  };
  if (auto req = unsupported("extensionsRequired"); !req.empty())
    fail(source, "requires unsupported glTF extension" + std::string(req.size() > 1 ? "s " : " ") + join(req) +
                     " (this loader supports plain glTF 2.0 and " + std::string(kSupported[0]) + ")");
  if (auto used = unsupported("extensionsUsed"); !used.empty())
    warnings.push_back("ignoring optional glTF extensions " + join(used));
}

struct ImageContext {
  bool decode = true;
  std::string source;
};

bool decode_image(tinygltf::Image* image, const int index, std::string* err, std::string*, int, int,
                  const unsigned char* bytes, int size, void* user) {
  auto* ctx = static_cast<ImageContext*>(user);
  image->width = image->height = 0;
  image->component = 4;
  image->bits = 8;
  image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  if (!ctx->decode) return true;
  std::string label = "image " + std::to_string(index) + (image->name.empty() ? "" : " '" + image->name + "'");
  int w = 0, h = 0, comp = 0;
  if (size <= 0 || !stbi_info_from_memory(bytes, size, &w, &h, &comp)) {
    if (err) *err += label + " is not a JPEG or PNG that can be decoded (" + (stbi_failure_reason() ? stbi_failure_reason() : "unknown") + ")\n";
    return false;
  }
  if (w <= 0 || h <= 0 || w > kMaxImageSide || h > kMaxImageSide) {
    if (err) *err += label + " is " + std::to_string(w) + "x" + std::to_string(h) + ", larger than " + std::to_string(kMaxImageSide) + " px a side\n";
    return false;
  }
  unsigned char* pixels = stbi_load_from_memory(bytes, size, &w, &h, &comp, 4);
  if (!pixels) {
    if (err) *err += label + " does not decode (" + (stbi_failure_reason() ? stbi_failure_reason() : "unknown") + ")\n";
    return false;
  }
  image->width = w;
  image->height = h;
  image->image.assign(pixels, pixels + std::size_t(w) * h * 4);
  stbi_image_free(pixels);
  return true;
}

}  // namespace

std::span<const std::string_view> supported_extensions() { return kSupported; }

int Model::find_node(std::string_view name) const {
  auto it = node_index.find(std::string(name));
  return it == node_index.end() ? -1 : it->second;
}

std::size_t Model::vertex_count() const {
  std::size_t n = 0;
  for (const auto& m : meshes)
    for (const auto& p : m.primitives) n += p.positions.size();
  return n;
}

std::size_t Model::triangle_count() const {
  std::size_t n = 0;
  for (const auto& m : meshes)
    for (const auto& p : m.primitives) n += p.indices.size() / 3;
  return n;
}

namespace {

// `g` is taken apart: its decoded images move into the Model instead of being copied (4 MB each).
Model convert(tinygltf::Model& g, const std::string& source, std::vector<std::string> warnings,
              const LoadOptions& options) {
  Model model;
  model.source = source;
  model.warnings = std::move(warnings);
  Reader rd(g, source);

  // Images and textures.
  model.images.resize(g.images.size());
  for (std::size_t i = 0; i < g.images.size(); ++i) {
    auto& gi = g.images[i];
    auto& im = model.images[i];
    im.name = gi.name.empty() ? gi.uri : gi.name;
    if (gi.width > 0 && gi.height > 0 && gi.image.size() == std::size_t(gi.width) * gi.height * 4) {
      im.width = gi.width;
      im.height = gi.height;
      im.rgba = std::move(gi.image);
    }
  }
  auto image_label = [&](int i) {
    const auto& gi = g.images[i];
    std::string s = "image " + std::to_string(i);
    if (!gi.uri.empty() && gi.uri.rfind("data:", 0) != 0) s += " '" + gi.uri + "'";
    else if (!gi.name.empty()) s += " '" + gi.name + "'";
    return s;
  };
  model.textures.resize(g.textures.size());
  for (std::size_t i = 0; i < g.textures.size(); ++i) {
    const auto& gt = g.textures[i];
    auto& t = model.textures[i];
    if (gt.source < -1 || gt.source >= int(g.images.size()))
      fail(source, "texture " + std::to_string(i) + " refers to image " + std::to_string(gt.source) + ", which does not exist");
    t.image = gt.source;
    if (gt.sampler >= 0 && gt.sampler < int(g.samplers.size())) {
      const auto& s = g.samplers[gt.sampler];
      t.repeat_s = s.wrapS == TINYGLTF_TEXTURE_WRAP_REPEAT;
      t.repeat_t = s.wrapT == TINYGLTF_TEXTURE_WRAP_REPEAT;
      t.mirror_s = s.wrapS == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT;
      t.mirror_t = s.wrapT == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT;
      t.nearest = s.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST;
    }
  }
  auto texture_ref = [&](int index, int texcoord, const std::string& what) {
    if (index < 0) return -1;
    if (index >= int(model.textures.size()))
      fail(source, what + " refers to texture " + std::to_string(index) + ", which does not exist");
    if (texcoord != 0) model.warnings.push_back(what + " uses TEXCOORD_" + std::to_string(texcoord) + "; TEXCOORD_0 is used instead");
    int image = model.textures[index].image;
    if (image < 0) return -1;
    if (options.decode_images && model.images[image].rgba.empty())
      fail(source, "missing texture: " + image_label(image) + " (used by " + what + ") could not be read");
    return index;
  };

  // Materials.
  for (std::size_t i = 0; i < g.materials.size(); ++i) {
    const auto& gm = g.materials[i];
    Material m;
    m.name = gm.name;
    std::string what = "material " + std::to_string(i) + (gm.name.empty() ? "" : " '" + gm.name + "'");
    const auto& pbr = gm.pbrMetallicRoughness;
    if (pbr.baseColorFactor.size() == 4)
      m.base_color = glm::vec4(pbr.baseColorFactor[0], pbr.baseColorFactor[1], pbr.baseColorFactor[2], pbr.baseColorFactor[3]);
    m.base_color_texture = texture_ref(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord, what + " base colour");
    m.normal_texture = texture_ref(gm.normalTexture.index, gm.normalTexture.texCoord, what + " normal map");
    m.normal_scale = float(gm.normalTexture.scale);
    m.metallic = float(std::clamp(pbr.metallicFactor, 0.0, 1.0));
    m.roughness = float(std::clamp(pbr.roughnessFactor, 0.0, 1.0));
    if (gm.emissiveFactor.size() == 3) m.emissive = glm::vec3(gm.emissiveFactor[0], gm.emissiveFactor[1], gm.emissiveFactor[2]);
    if (auto it = gm.extensions.find("KHR_materials_emissive_strength"); it != gm.extensions.end()) {
      const auto& s = it->second.Get("emissiveStrength");
      if (s.IsNumber()) m.emissive *= float(s.GetNumberAsDouble());
    }
    m.double_sided = gm.doubleSided;
    if (gm.alphaMode == "MASK") m.alpha_mode = AlphaMode::Mask;
    else if (gm.alphaMode == "BLEND") m.alpha_mode = AlphaMode::Blend;
    m.alpha_cutoff = float(gm.alphaCutoff);
    model.materials.push_back(m);
  }

  // Nodes.
  model.nodes.resize(g.nodes.size());
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    const auto& gn = g.nodes[i];
    Node& n = model.nodes[i];
    n.name = gn.name.empty() ? "node" + std::to_string(i) : gn.name;
    std::string what = "node " + std::to_string(i) + " '" + n.name + "'";
    if (gn.matrix.size() == 16) {
      glm::mat4 m = glm::make_mat4(gn.matrix.data());
      glm::vec3 skew;
      glm::vec4 persp;
      glm::quat r;
      if (!glm::decompose(m, n.scale, r, n.translation, skew, persp)) fail(source, what + " has a singular matrix");
      n.rotation = glm::normalize(r);
    } else {
      if (gn.translation.size() == 3) n.translation = glm::vec3(gn.translation[0], gn.translation[1], gn.translation[2]);
      if (gn.rotation.size() == 4) {
        glm::quat q(float(gn.rotation[3]), float(gn.rotation[0]), float(gn.rotation[1]), float(gn.rotation[2]));
        float len = glm::length(q);
        n.rotation = len > 1e-6f && std::isfinite(len) ? q / len : glm::quat(1, 0, 0, 0);
      }
      if (gn.scale.size() == 3) n.scale = glm::vec3(gn.scale[0], gn.scale[1], gn.scale[2]);
    }
    for (float v : {n.translation.x, n.translation.y, n.translation.z, n.scale.x, n.scale.y, n.scale.z})
      if (!std::isfinite(v)) fail(source, what + " has a non-finite transform");
    if (gn.mesh < -1 || gn.mesh >= int(g.meshes.size())) fail(source, what + " refers to mesh " + std::to_string(gn.mesh) + ", which does not exist");
    if (gn.skin < -1 || gn.skin >= int(g.skins.size())) fail(source, what + " refers to skin " + std::to_string(gn.skin) + ", which does not exist");
    n.mesh = gn.mesh;
    n.skin = gn.mesh >= 0 ? gn.skin : -1;
    for (int c : gn.children) {
      if (c < 0 || c >= int(g.nodes.size())) fail(source, what + " has child " + std::to_string(c) + ", which does not exist");
      if (model.nodes[c].parent >= 0 || std::size_t(c) == i)
        fail(source, "node " + std::to_string(c) + " has more than one parent (the node graph is not a tree)");
      model.nodes[c].parent = int(i);
      n.children.push_back(c);
    }
    model.node_index.emplace(n.name, int(i));
  }

  // A parent chain longer than the node count goes round a cycle.
  for (std::size_t i = 0; i < model.nodes.size(); ++i) {
    std::size_t steps = 0;
    for (int p = model.nodes[i].parent; p >= 0; p = model.nodes[p].parent)
      if (++steps > model.nodes.size()) fail(source, "the node graph has a cycle through node " + std::to_string(i));
  }

  // Scene roots and evaluation order (a cycle leaves nodes unreachable from any parentless node).
  int scene = g.defaultScene >= 0 && g.defaultScene < int(g.scenes.size()) ? g.defaultScene : (g.scenes.empty() ? -1 : 0);
  if (scene >= 0) {
    for (int r : g.scenes[scene].nodes) {
      if (r < 0 || r >= int(model.nodes.size())) fail(source, "the scene refers to node " + std::to_string(r) + ", which does not exist");
      if (model.nodes[r].parent >= 0) continue;  // listed twice or not a root: reached through its parent
      if (std::find(model.roots.begin(), model.roots.end(), r) == model.roots.end()) model.roots.push_back(r);
    }
  } else {
    for (std::size_t i = 0; i < model.nodes.size(); ++i)
      if (model.nodes[i].parent < 0) model.roots.push_back(int(i));
  }
  {
    std::vector<int> stack(model.roots.rbegin(), model.roots.rend());
    std::vector<char> seen(model.nodes.size(), 0);
    while (!stack.empty()) {
      int n = stack.back();
      stack.pop_back();
      if (seen[n]) fail(source, "the node graph has a cycle through node " + std::to_string(n));
      seen[n] = 1;
      model.order.push_back(n);
      for (auto it = model.nodes[n].children.rbegin(); it != model.nodes[n].children.rend(); ++it) stack.push_back(*it);
    }
  }

  // Skins.
  for (std::size_t i = 0; i < g.skins.size(); ++i) {
    const auto& gs = g.skins[i];
    Skin s;
    s.name = gs.name;
    std::string what = "skin " + std::to_string(i) + (gs.name.empty() ? "" : " '" + gs.name + "'");
    if (gs.joints.size() > kMaxJoints)
      fail(source, what + " has " + std::to_string(gs.joints.size()) + " joints; at most " + std::to_string(kMaxJoints) + " are supported");
    for (int j : gs.joints) {
      if (j < 0 || j >= int(model.nodes.size())) fail(source, what + " has joint " + std::to_string(j) + ", which is not a node");
      s.joints.push_back(j);
    }
    s.inverse_bind.assign(s.joints.size(), glm::mat4(1.0f));
    if (gs.inverseBindMatrices >= 0) {
      auto m = rd.floats(gs.inverseBindMatrices, 16, what + " inverse bind matrices");
      if (m.size() / 16 < s.joints.size()) fail(source, what + " has fewer inverse bind matrices than joints");
      for (std::size_t j = 0; j < s.joints.size(); ++j) s.inverse_bind[j] = glm::make_mat4(m.data() + 16 * j);
    }
    model.skins.push_back(std::move(s));
  }

  convert_meshes(g, rd, source, model);
  prepare_model(model, options);
  return model;
}

Model load_parsed(std::span<const std::uint8_t> bytes, bool binary, const std::string& source,
                  const std::string& base_dir, const LoadOptions& options) {
  std::vector<std::string> warnings;
  std::string_view json = binary ? glb_json(bytes, source)
                                 : std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  check_extensions(json, source, warnings);

  tinygltf::TinyGLTF loader;
  ImageContext ctx{options.decode_images, source};
  loader.SetImageLoader(decode_image, &ctx);
  if (base_dir.empty()) {
    // Loading from memory: external files (buffers, images) are never read.
    tinygltf::FsCallbacks fs{};
    fs.FileExists = [](const std::string&, void*) { return false; };
    fs.ExpandFilePath = [](const std::string& p, void*) { return p; };
    fs.ReadWholeFile = [](std::vector<unsigned char>*, std::string* err, const std::string& p, void*) {
      if (err) *err += "external file '" + p + "' is not read when loading from memory\n";
      return false;
    };
    fs.WriteWholeFile = [](std::string*, const std::string&, const std::vector<unsigned char>&, void*) { return false; };
    loader.SetFsCallbacks(fs);
  }
  tinygltf::Model g;
  std::string err, warn;
  bool ok = binary ? loader.LoadBinaryFromMemory(&g, &err, &warn, bytes.data(), unsigned(bytes.size()), base_dir)
                   : loader.LoadASCIIFromString(&g, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                                unsigned(bytes.size()), base_dir);
  if (!ok) fail(source, trim(err.empty() ? "tinygltf could not parse the file" : err));
  if (!warn.empty()) {
    std::istringstream lines(warn);
    for (std::string line; std::getline(lines, line);)
      if (!line.empty()) warnings.push_back(line);
  }
  return convert(g, source, std::move(warnings), options);
}

}  // namespace

Model load_model(const std::filesystem::path& path, const LoadOptions& options) {
  std::string source = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(source, "cannot open the file");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) fail(source, "cannot read the file");
  if (bytes.size() > std::numeric_limits<unsigned>::max()) fail(source, "the file is larger than 4 GiB");
  bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  if (!binary && path.extension() == ".glb") glb_json(bytes, source);  // gives the precise container error
  std::string base = path.parent_path().string();
  return load_parsed(bytes, binary, source, base.empty() ? "." : base, options);
}

Model load_model_from_memory(std::span<const std::uint8_t> bytes, const std::string& name, const LoadOptions& options) {
  if (bytes.size() > std::numeric_limits<unsigned>::max()) fail(name, "larger than 4 GiB");
  bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  if (!binary) glb_json(bytes, name);
  return load_parsed(bytes, true, name, "", options);
}

}  // namespace dubravka::render
