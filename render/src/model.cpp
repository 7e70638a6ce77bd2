// glTF 2.0 loading: tinygltf parses, this file checks every index and byte range and converts to
// dubravka::render::Model (see model.hpp).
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
#include "lod.hpp"

namespace dubravka::render {
namespace {

constexpr std::size_t kMaxElements = 1u << 24;   // per accessor
constexpr int kMaxImageSide = 8192;
constexpr std::size_t kMaxJoints = 256;          // the renderer's joint uniform block

constexpr std::array<std::string_view, 1> kSupported = {"KHR_materials_emissive_strength"};

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw LoadError(source + ": " + what);
}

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

// ---- accessors ---------------------------------------------------------------------------------------

int component_size(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
  }
}

int component_count(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT2: return 4;
    case TINYGLTF_TYPE_MAT3: return 9;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;
  }
}

double read_component(const std::uint8_t* p, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      std::int8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? p[0] / 255.0 : p[0];
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_INT: {
      std::int32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float v;
      std::memcpy(&v, p, 4);
      return std::isfinite(v) ? v : 0.0;
    }
    default: return 0;
  }
}

class Reader {
 public:
  Reader(const tinygltf::Model& m, const std::string& source) : m_(m), source_(source) {}

  // A validated pointer to `count` elements of `elem_size` bytes in a buffer view, with its stride.
  struct Range {
    const std::uint8_t* data = nullptr;
    std::size_t stride = 0;
  };
  Range view_range(int view_index, std::size_t byte_offset, std::size_t count, std::size_t elem_size,
                   const std::string& what) const {
    if (view_index < 0 || view_index >= int(m_.bufferViews.size()))
      fail(source_, what + ": buffer view " + std::to_string(view_index) + " does not exist");
    const auto& view = m_.bufferViews[view_index];
    if (view.buffer < 0 || view.buffer >= int(m_.buffers.size()))
      fail(source_, what + ": buffer " + std::to_string(view.buffer) + " does not exist");
    const auto& buffer = m_.buffers[view.buffer];
    if (view.byteOffset > buffer.data.size() || view.byteLength > buffer.data.size() - view.byteOffset)
      fail(source_, what + ": buffer view " + std::to_string(view_index) + " runs past the end of its buffer (truncated file?)");
    std::size_t stride = view.byteStride ? view.byteStride : elem_size;
    if (stride < elem_size) fail(source_, what + ": byte stride smaller than the element");
    if (count > 0) {
      std::uint64_t need = std::uint64_t(byte_offset) + std::uint64_t(stride) * (count - 1) + elem_size;
      if (need > view.byteLength)
        fail(source_, what + ": " + std::to_string(count) + " elements run past the end of buffer view " +
                          std::to_string(view_index));
    }
    return {buffer.data.data() + view.byteOffset + byte_offset, stride};
  }

  const tinygltf::Accessor& accessor(int index, const std::string& what) const {
    if (index < 0 || index >= int(m_.accessors.size()))
      fail(source_, what + ": accessor " + std::to_string(index) + " does not exist");
    const auto& a = m_.accessors[index];
    if (a.count > kMaxElements) fail(source_, what + ": accessor " + std::to_string(index) + " has too many elements");
    if (!component_size(a.componentType) || !component_count(a.type))
      fail(source_, what + ": accessor " + std::to_string(index) + " has an unknown component type");
    return a;
  }

  // Dense floats, `components` per element (the accessor must have exactly that many).
  std::vector<float> floats(int index, int components, const std::string& what) const {
    const auto& a = accessor(index, what);
    int n = component_count(a.type);
    if (n != components)
      fail(source_, what + ": accessor " + std::to_string(index) + " has " + std::to_string(n) +
                        " components, expected " + std::to_string(components));
    int cs = component_size(a.componentType);
    std::vector<float> out(a.count * n, 0.0f);
    if (a.bufferView >= 0) {
      Range r = view_range(a.bufferView, a.byteOffset, a.count, std::size_t(cs) * n, what);
      for (std::size_t i = 0; i < a.count; ++i)
        for (int c = 0; c < n; ++c)
          out[i * n + c] = float(read_component(r.data + i * r.stride + c * cs, a.componentType, a.normalized));
    } else if (!a.sparse.isSparse) {
      fail(source_, what + ": accessor " + std::to_string(index) + " has neither a buffer view nor sparse values");
    }
    if (a.sparse.isSparse) {
      std::vector<std::uint32_t> idx;
      std::vector<float> values;
      sparse(a, index, what, idx, values);
      for (std::size_t k = 0; k < idx.size(); ++k)
        for (int c = 0; c < n; ++c) out[std::size_t(idx[k]) * n + c] = values[k * n + c];
    }
    return out;
  }

  // The sparse part of an accessor: element indices (checked < count) and their values.
  void sparse(const tinygltf::Accessor& a, int index, const std::string& what, std::vector<std::uint32_t>& idx,
              std::vector<float>& values) const {
    const auto& s = a.sparse;
    std::string label = what + ": sparse accessor " + std::to_string(index);
    if (s.count < 0 || std::size_t(s.count) > a.count) fail(source_, label + " has a bad count");
    int ics = component_size(s.indices.componentType);
    if (s.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        s.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        s.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      fail(source_, label + " has indices of a bad type");
    if (s.indices.byteOffset < 0 || s.values.byteOffset < 0) fail(source_, label + " has a negative offset");
    Range ri = view_range(s.indices.bufferView, s.indices.byteOffset, s.count, ics, label + " indices");
    int n = component_count(a.type);
    int cs = component_size(a.componentType);
    Range rv = view_range(s.values.bufferView, s.values.byteOffset, s.count, std::size_t(cs) * n, label + " values");
    ri.stride = ics;  // sparse data is tightly packed
    rv.stride = std::size_t(cs) * n;
    idx.resize(s.count);
    values.resize(std::size_t(s.count) * n);
    for (int k = 0; k < s.count; ++k) {
      double v = read_component(ri.data + std::size_t(k) * ics, s.indices.componentType, false);
      if (v >= double(a.count)) fail(source_, label + " refers to element " + std::to_string(std::uint64_t(v)) + " of " + std::to_string(a.count));
      idx[k] = std::uint32_t(v);
      for (int c = 0; c < n; ++c)
        values[std::size_t(k) * n + c] = float(read_component(rv.data + k * rv.stride + c * cs, a.componentType, a.normalized));
    }
  }

  std::vector<std::uint32_t> uints(int index, const std::string& what) const {
    const auto& a = accessor(index, what);
    if (a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT) fail(source_, what + ": accessor " + std::to_string(index) + " must hold integers");
    std::vector<float> unused;
    int n = component_count(a.type);
    int cs = component_size(a.componentType);
    std::vector<std::uint32_t> out(a.count * n, 0);
    if (a.bufferView >= 0) {
      Range r = view_range(a.bufferView, a.byteOffset, a.count, std::size_t(cs) * n, what);
      for (std::size_t i = 0; i < a.count; ++i)
        for (int c = 0; c < n; ++c) {
          double v = read_component(r.data + i * r.stride + c * cs, a.componentType, false);
          out[i * n + c] = v < 0 ? 0u : std::uint32_t(v);
        }
    } else if (!a.sparse.isSparse) {
      fail(source_, what + ": accessor " + std::to_string(index) + " has neither a buffer view nor sparse values");
    }
    if (a.sparse.isSparse) {
      std::vector<std::uint32_t> idx;
      std::vector<float> values;
      sparse(a, index, what, idx, values);
      for (std::size_t k = 0; k < idx.size(); ++k)
        for (int c = 0; c < n; ++c) out[std::size_t(idx[k]) * n + c] = std::uint32_t(std::max(0.0f, values[k * n + c]));
    }
    return out;
  }

  std::size_t count(int index, const std::string& what) const { return accessor(index, what).count; }

 private:
  const tinygltf::Model& m_;
  const std::string& source_;
};

// ---- geometry helpers -------------------------------------------------------------------------------------

void compute_normals(Primitive& p) {
  p.normals.assign(p.positions.size(), glm::vec3(0.0f));
  for (std::size_t t = 0; t + 2 < p.indices.size(); t += 3) {
    auto a = p.indices[t], b = p.indices[t + 1], c = p.indices[t + 2];
    glm::vec3 n = glm::cross(p.positions[b] - p.positions[a], p.positions[c] - p.positions[a]);
    p.normals[a] += n;
    p.normals[b] += n;
    p.normals[c] += n;
  }
  for (auto& n : p.normals) n = glm::length(n) > 0 ? glm::normalize(n) : glm::vec3(0, 1, 0);
}

// Per-vertex tangents from UV gradients (accumulated per triangle, Gram-Schmidt against the normal).
void compute_tangents(Primitive& p) {
  std::size_t n = p.positions.size();
  std::vector<glm::vec3> tan(n, glm::vec3(0.0f)), bit(n, glm::vec3(0.0f));
  for (std::size_t t = 0; t + 2 < p.indices.size(); t += 3) {
    std::uint32_t i[3] = {p.indices[t], p.indices[t + 1], p.indices[t + 2]};
    glm::vec3 e1 = p.positions[i[1]] - p.positions[i[0]], e2 = p.positions[i[2]] - p.positions[i[0]];
    glm::vec2 d1 = p.uvs[i[1]] - p.uvs[i[0]], d2 = p.uvs[i[2]] - p.uvs[i[0]];
    float det = d1.x * d2.y - d2.x * d1.y;
    if (std::abs(det) < 1e-12f) continue;
    float r = 1.0f / det;
    glm::vec3 s = (e1 * d2.y - e2 * d1.y) * r;
    glm::vec3 u = (e2 * d1.x - e1 * d2.x) * r;
    for (auto k : i) {
      tan[k] += s;
      bit[k] += u;
    }
  }
  p.tangents.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    glm::vec3 nn = p.normals[k];
    glm::vec3 t = tan[k] - nn * glm::dot(nn, tan[k]);
    if (glm::length(t) < 1e-12f) {
      t = std::abs(nn.x) < 0.9f ? glm::cross(nn, glm::vec3(1, 0, 0)) : glm::cross(nn, glm::vec3(0, 1, 0));
    }
    t = glm::normalize(t);
    float w = glm::dot(glm::cross(nn, t), bit[k]) < 0.0f ? -1.0f : 1.0f;
    p.tangents[k] = glm::vec4(t, w);
  }
}

glm::mat4 local_matrix(const Node& n) {
  glm::mat4 m = glm::translate(glm::mat4(1.0f), n.translation) * glm::mat4_cast(n.rotation);
  return glm::scale(m, n.scale);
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

  // Meshes.
  bool dropped_target_normals = false;
  for (std::size_t mi = 0; mi < g.meshes.size(); ++mi) {
    const auto& gm = g.meshes[mi];
    Mesh mesh;
    mesh.name = gm.name.empty() ? "mesh" + std::to_string(mi) : gm.name;
    std::size_t target_count = gm.primitives.empty() ? 0 : gm.primitives[0].targets.size();
    if (gm.extras.Has("targetNames") && gm.extras.Get("targetNames").IsArray()) {
      const auto& names = gm.extras.Get("targetNames");
      for (std::size_t k = 0; k < names.ArrayLen(); ++k)
        mesh.target_names.push_back(names.Get(int(k)).IsString() ? names.Get(int(k)).Get<std::string>() : "target" + std::to_string(k));
    }
    for (std::size_t k = mesh.target_names.size(); k < target_count; ++k) mesh.target_names.push_back("target" + std::to_string(k));
    for (std::size_t pi = 0; pi < gm.primitives.size(); ++pi) {
      const auto& gp = gm.primitives[pi];
      std::string what = "mesh " + std::to_string(mi) + " '" + mesh.name + "' primitive " + std::to_string(pi);
      if (gp.mode != TINYGLTF_MODE_TRIANGLES && gp.mode != TINYGLTF_MODE_TRIANGLE_STRIP && gp.mode != TINYGLTF_MODE_TRIANGLE_FAN && gp.mode != -1) {
        model.warnings.push_back(what + ": points and lines are not drawn");
        continue;
      }
      auto attr = [&](const char* name) {
        auto it = gp.attributes.find(name);
        return it == gp.attributes.end() ? -1 : it->second;
      };
      Primitive p;
      int pos = attr("POSITION");
      if (pos < 0) fail(source, what + " has no POSITION");
      auto f = rd.floats(pos, 3, what + " POSITION");
      std::size_t n = f.size() / 3;
      p.positions.resize(n);
      std::memcpy(p.positions.data(), f.data(), f.size() * sizeof(float));
      auto same_count = [&](int acc, const char* name) {
        if (rd.count(acc, what + " " + name) != n)
          fail(source, what + " " + name + " has " + std::to_string(rd.count(acc, what)) + " elements, POSITION has " + std::to_string(n));
      };
      // Indices, as a triangle list.
      std::vector<std::uint32_t> idx;
      if (gp.indices >= 0) {
        idx = rd.uints(gp.indices, what + " indices");
        if (component_count(rd.accessor(gp.indices, what).type) != 1) fail(source, what + " indices are not scalars");
      } else {
        idx.resize(n);
        std::iota(idx.begin(), idx.end(), 0u);
      }
      for (auto v : idx)
        if (v >= n) fail(source, what + " has index " + std::to_string(v) + " but only " + std::to_string(n) + " vertices");
      if (gp.mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        for (std::size_t k = 0; k + 2 < idx.size(); ++k) {
          if (k % 2 == 0) p.indices.insert(p.indices.end(), {idx[k], idx[k + 1], idx[k + 2]});
          else p.indices.insert(p.indices.end(), {idx[k + 1], idx[k], idx[k + 2]});
        }
      } else if (gp.mode == TINYGLTF_MODE_TRIANGLE_FAN) {
        for (std::size_t k = 1; k + 1 < idx.size(); ++k) p.indices.insert(p.indices.end(), {idx[0], idx[k], idx[k + 1]});
      } else {
        idx.resize(idx.size() / 3 * 3);
        p.indices = std::move(idx);
      }
      if (int a = attr("NORMAL"); a >= 0) {
        same_count(a, "NORMAL");
        auto v = rd.floats(a, 3, what + " NORMAL");
        p.normals.resize(n);
        for (std::size_t k = 0; k < n; ++k) {
          glm::vec3 nn(v[3 * k], v[3 * k + 1], v[3 * k + 2]);
          p.normals[k] = glm::length(nn) > 1e-12f ? glm::normalize(nn) : glm::vec3(0, 1, 0);
        }
      } else {
        compute_normals(p);
      }
      if (int a = attr("TEXCOORD_0"); a >= 0) {
        same_count(a, "TEXCOORD_0");
        auto v = rd.floats(a, 2, what + " TEXCOORD_0");
        p.uvs.resize(n);
        std::memcpy(p.uvs.data(), v.data(), v.size() * sizeof(float));
      } else {
        p.uvs.assign(n, glm::vec2(0.0f));
      }
      // Skinning: up to two sets of four influences, the four largest kept and renormalised.
      if (int a = attr("JOINTS_0"), w = attr("WEIGHTS_0"); a >= 0 && w >= 0) {
        std::vector<std::pair<std::vector<std::uint32_t>, std::vector<float>>> sets;
        for (int set = 0; set < 2; ++set) {
          std::string js = "JOINTS_" + std::to_string(set), ws = "WEIGHTS_" + std::to_string(set);
          int ja = attr(js.c_str()), wa = attr(ws.c_str());
          if (ja < 0 || wa < 0) break;
          same_count(ja, js.c_str());
          same_count(wa, ws.c_str());
          auto jv = rd.uints(ja, what + " " + js);
          if (jv.size() != n * 4) fail(source, what + " " + js + " is not VEC4");
          sets.emplace_back(std::move(jv), rd.floats(wa, 4, what + " " + ws));
        }
        p.joints.resize(n);
        p.weights.resize(n);
        for (std::size_t k = 0; k < n; ++k) {
          std::array<std::pair<float, std::uint32_t>, 8> inf{};
          std::size_t m = 0;
          for (const auto& [jv, wv] : sets)
            for (int c = 0; c < 4; ++c) inf[m++] = {std::max(0.0f, wv[4 * k + c]), jv[4 * k + c]};
          std::partial_sort(inf.begin(), inf.begin() + 4, inf.begin() + m,
                            [](const auto& x, const auto& y) { return x.first > y.first; });
          float sum = inf[0].first + inf[1].first + inf[2].first + inf[3].first;
          for (int c = 0; c < 4; ++c) {
            if (inf[c].second > 0xFFFFu) fail(source, what + " has a joint index out of range");
            p.joints[k][c] = std::uint16_t(inf[c].second);
            p.weights[k][c] = sum > 0 ? inf[c].first / sum : (c == 0 ? 1.0f : 0.0f);
            if (p.weights[k][c] == 0.0f) p.joints[k][c] = 0;
          }
        }
      }
      // Morph targets: POSITION deltas, kept sparse.
      if (gp.targets.size() != target_count)
        fail(source, what + " has " + std::to_string(gp.targets.size()) + " morph targets, the mesh's first primitive " + std::to_string(target_count));
      for (std::size_t t = 0; t < gp.targets.size(); ++t) {
        MorphTarget mt;
        mt.name = mesh.target_names[t];
        const auto& target = gp.targets[t];
        if (target.count("NORMAL") || target.count("TANGENT")) dropped_target_normals = true;
        auto it = target.find("POSITION");
        if (it != target.end()) {
          std::string twhat = what + " morph target " + std::to_string(t) + " '" + mt.name + "'";
          const auto& acc = rd.accessor(it->second, twhat);
          if (acc.count != n) fail(source, twhat + " has " + std::to_string(acc.count) + " elements, POSITION has " + std::to_string(n));
          if (acc.sparse.isSparse && acc.bufferView < 0) {
            std::vector<std::uint32_t> vi;
            std::vector<float> vv;
            if (component_count(acc.type) != 3) fail(source, twhat + " is not VEC3");
            rd.sparse(acc, it->second, twhat, vi, vv);
            std::vector<std::size_t> order(vi.size());
            std::iota(order.begin(), order.end(), 0);
            std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return vi[x] < vi[y]; });
            for (std::size_t k : order) {
              glm::vec3 d(vv[3 * k], vv[3 * k + 1], vv[3 * k + 2]);
              if (!mt.vertices.empty() && mt.vertices.back() == vi[k]) {
                mt.deltas.back() = d;  // a repeated index: the later value wins
              } else {
                mt.vertices.push_back(vi[k]);
                mt.deltas.push_back(d);
              }
            }
          } else {
            auto v = rd.floats(it->second, 3, twhat);
            for (std::size_t k = 0; k < n; ++k) {
              glm::vec3 d(v[3 * k], v[3 * k + 1], v[3 * k + 2]);
              if (d != glm::vec3(0.0f)) {
                mt.vertices.push_back(std::uint32_t(k));
                mt.deltas.push_back(d);
              }
            }
          }
        }
        p.targets.push_back(std::move(mt));
      }
      if (gp.material < -1 || gp.material >= int(model.materials.size()))
        fail(source, what + " refers to material " + std::to_string(gp.material) + ", which does not exist");
      p.material = gp.material;
      if (int a = attr("TANGENT"); a >= 0) {
        same_count(a, "TANGENT");
        auto v = rd.floats(a, 4, what + " TANGENT");
        p.tangents.resize(n);
        std::memcpy(p.tangents.data(), v.data(), v.size() * sizeof(float));
      } else if (p.material >= 0 && model.materials[p.material].normal_texture >= 0 && attr("TEXCOORD_0") >= 0) {
        compute_tangents(p);
      }
      if (n > 0) {
        p.min = p.max = p.positions[0];
        for (const auto& v : p.positions) {
          p.min = glm::min(p.min, v);
          p.max = glm::max(p.max, v);
        }
      }
      mesh.primitives.push_back(std::move(p));
    }
    model.meshes.push_back(std::move(mesh));
  }
  if (dropped_target_normals) model.warnings.push_back("morph target normals and tangents are ignored");

  // Every skinned node's joint indices must fall inside its skin.
  for (std::size_t i = 0; i < model.nodes.size(); ++i) {
    Node& node = model.nodes[i];
    if (node.mesh < 0) continue;
    bool has_joints = false;
    std::uint32_t max_joint = 0;
    for (const auto& p : model.meshes[node.mesh].primitives)
      for (std::size_t k = 0; k < p.joints.size(); ++k) {
        has_joints = true;
        for (int c = 0; c < 4; ++c)
          if (p.weights[k][c] > 0) max_joint = std::max<std::uint32_t>(max_joint, p.joints[k][c]);
      }
    if (node.skin >= 0 && !has_joints) {
      model.warnings.push_back("node '" + node.name + "' has a skin but its mesh has no joints; drawn rigid");
      node.skin = -1;
    }
    if (node.skin < 0 && has_joints) {
      bool all = true;
      for (const auto& p : model.meshes[node.mesh].primitives) all = all && !p.joints.empty();
      (void)all;  // rigid: JOINTS are ignored
    }
    if (node.skin >= 0 && max_joint >= model.skins[node.skin].joints.size())
      fail(source, "mesh '" + model.meshes[node.mesh].name + "' uses joint " + std::to_string(max_joint) + " but skin " +
                       std::to_string(node.skin) + " has " + std::to_string(model.skins[node.skin].joints.size()));
  }

  // Morph target names.
  for (std::size_t mi = 0; mi < model.meshes.size(); ++mi)
    for (std::size_t t = 0; t < model.meshes[mi].target_names.size(); ++t)
      model.morph_index[model.meshes[mi].target_names[t]].emplace_back(int(mi), int(t));

  // Rest-pose bounds, skinning on the CPU once.
  std::vector<glm::mat4> world(model.nodes.size(), glm::mat4(1.0f));
  for (int n : model.order) {
    glm::mat4 local = local_matrix(model.nodes[n]);
    world[n] = model.nodes[n].parent >= 0 ? world[model.nodes[n].parent] * local : local;
  }
  bool any = false;
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  std::vector<char> reachable(model.nodes.size(), 0);
  for (int n : model.order) reachable[n] = 1;
  std::vector<char> has_lods(model.meshes.size(), 0);
  model.joint_boxes.assign(model.nodes.size(), Model::JointBox{});
  std::vector<glm::mat4> inverse_world(world.size());
  for (std::size_t n = 0; n < world.size(); ++n) inverse_world[n] = glm::inverse(world[n]);
  for (std::size_t i = 0; i < model.nodes.size(); ++i) {
    const Node& node = model.nodes[i];
    if (node.mesh < 0 || !reachable[i]) continue;
    std::vector<glm::mat4> joints;
    if (node.skin >= 0) {
      const Skin& s = model.skins[node.skin];
      for (std::size_t j = 0; j < s.joints.size(); ++j) joints.push_back(world[s.joints[j]] * s.inverse_bind[j]);
    }
    // Levels of detail from the first node that shows the mesh (its rest pose gives the errors in metres).
    bool lods = options.build_lods && !has_lods[std::size_t(node.mesh)];
    has_lods[std::size_t(node.mesh)] = 1;
    for (auto& p : model.meshes[node.mesh].primitives) {
      std::vector<glm::vec3> placed;
      if (lods) placed.reserve(p.positions.size());
      for (std::size_t k = 0; k < p.positions.size(); ++k) {
        glm::vec4 v(p.positions[k], 1.0f);
        glm::vec4 w(0.0f);
        if (!joints.empty()) {
          for (int c = 0; c < 4; ++c) w += p.weights[k][c] * (joints[p.joints[k][c]] * v);
          // The vertex follows its strongest joint most: that joint's reach covers it.
          int strongest = 0;
          for (int c = 1; c < 4; ++c)
            if (p.weights[k][c] > p.weights[k][strongest]) strongest = c;
          int joint = model.skins[node.skin].joints[p.joints[k][strongest]];
          glm::vec3 local(inverse_world[std::size_t(joint)] * w);
          Model::JointBox& box = model.joint_boxes[std::size_t(joint)];
          box.min = glm::min(box.min, local);
          box.max = glm::max(box.max, local);
        } else {
          w = world[i] * v;
        }
        lo = glm::min(lo, glm::vec3(w));
        hi = glm::max(hi, glm::vec3(w));
        any = true;
        if (lods) placed.emplace_back(w);
      }
      if (lods) {
        const Material* mat = p.material >= 0 ? &model.materials[std::size_t(p.material)] : nullptr;
        p.indices = cache_ordered(p, mat);
        p.lods = build_lods(p, placed, mat && mat->alpha_mode == AlphaMode::Blend);
      }
    }
  }
  if (any && std::isfinite(lo.x + lo.y + lo.z + hi.x + hi.y + hi.z)) {
    model.rest_min = lo;
    model.rest_max = hi;
  }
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
