// The glTF loader on the shared characters and on small hand-made files, good and bad.
#include <cstring>
#include <functional>
#include <set>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "render_test_support.hpp"

namespace dubravka::render {
namespace {

using nlohmann::json;
using test::assets;
using test::dubravka;

std::vector<std::uint8_t> read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void put_u32(std::vector<std::uint8_t>& v, std::uint32_t x) {
  for (int i = 0; i < 4; ++i) v.push_back(std::uint8_t(x >> (8 * i)));
}

std::vector<std::uint8_t> make_glb(const json& j, std::vector<std::uint8_t> bin) {
  std::string text = j.dump();
  while (text.size() % 4) text += ' ';
  while (bin.size() % 4) bin.push_back(0);
  std::vector<std::uint8_t> out;
  out.insert(out.end(), {'g', 'l', 'T', 'F'});
  put_u32(out, 2);
  put_u32(out, std::uint32_t(12 + 8 + text.size() + (bin.empty() ? 0 : 8 + bin.size())));
  put_u32(out, std::uint32_t(text.size()));
  put_u32(out, 0x4E4F534A);
  out.insert(out.end(), text.begin(), text.end());
  if (!bin.empty()) {
    put_u32(out, std::uint32_t(bin.size()));
    put_u32(out, 0x004E4942);
    out.insert(out.end(), bin.begin(), bin.end());
  }
  return out;
}

template <typename T>
void append(std::vector<std::uint8_t>& bin, std::initializer_list<T> values) {
  for (T v : values) {
    std::uint8_t b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    bin.insert(bin.end(), b, b + sizeof(T));
  }
}

// One triangle: positions (36 bytes) then three ushort indices (6 bytes, padded to 8).
struct Triangle {
  json j;
  std::vector<std::uint8_t> bin;
  Triangle() {
    append<float>(bin, {0, 0, 0, 1, 0, 0, 0, 1, 0});
    append<std::uint16_t>(bin, {0, 1, 2, 0});
    j = json::parse(R"({
      "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
      "nodes": [{"name": "tri", "mesh": 0}],
      "meshes": [{"name": "m", "primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
      "accessors": [
        {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0,0,0], "max": [1,1,0]},
        {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}],
      "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
      "buffers": [{"byteLength": 44}]})");
  }
  Model load() const {
    auto bytes = make_glb(j, bin);
    return load_model_from_memory(bytes, "triangle.glb");
  }
};

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const LoadError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(RenderLoader, MinimalTriangle) {
  Model m = Triangle().load();
  ASSERT_EQ(m.meshes.size(), 1u);
  EXPECT_EQ(m.meshes[0].primitives[0].indices.size(), 3u);
  EXPECT_EQ(m.meshes[0].primitives[0].normals.size(), 3u);  // computed
  EXPECT_NEAR(m.meshes[0].primitives[0].normals[0].z, 1.0f, 1e-5f);
  EXPECT_EQ(m.find_node("tri"), 0);
  EXPECT_NEAR(m.rest_max.x, 1.0f, 1e-6f);
}

TEST(RenderLoader, DubravkaGlb) {
  auto m = dubravka();
  EXPECT_EQ(m->skins.size(), 8u);
  EXPECT_EQ(m->skins[0].joints.size(), 84u);
  for (const char* joint : {"Hips", "Spine2", "Neck", "Head", "LeftEye", "RightEye", "LeftArm", "RightForeArm", "LeftHandIndex1"})
    EXPECT_GE(m->find_node(joint), 0) << joint;
  // 65 face morphs, stored as sparse accessors: 77358 vertex deltas in all.
  int face = -1;
  for (std::size_t i = 0; i < m->meshes.size(); ++i)
    if (m->meshes[i].name == "H_DDS_HighRes") face = int(i);
  ASSERT_GE(face, 0);
  const auto& prim = m->meshes[face].primitives[0];
  EXPECT_EQ(prim.targets.size(), 65u);
  std::size_t deltas = 0;
  for (const auto& t : prim.targets) {
    deltas += t.vertices.size();
    EXPECT_TRUE(std::is_sorted(t.vertices.begin(), t.vertices.end()));
  }
  EXPECT_EQ(deltas, 77358u);
  for (const char* morph : {"h_expressions.RsmileOpen_h", "h_expressions.AE_AA_h", "h_expressions.LeyeClose_h", "h_expressions.RbrowUp_h"})
    EXPECT_TRUE(m->morph_index.count(morph)) << morph;
  // Weights renormalised, textures decoded, tangents made for the normal map.
  for (const auto& mesh : m->meshes)
    for (const auto& p : mesh.primitives)
      for (const auto& w : p.weights) ASSERT_NEAR(w.x + w.y + w.z + w.w, 1.0f, 1e-4f);
  EXPECT_EQ(m->images.size(), 3u);
  for (const auto& im : m->images) EXPECT_GT(im.width, 0);
  EXPECT_FALSE(prim.tangents.empty());
  // A standing person about 1.7 m tall, feet at 0.
  EXPECT_NEAR(m->rest_min.y, 0.0f, 0.03f);
  EXPECT_NEAR(m->rest_max.y, 1.73f, 0.05f);
}

TEST(RenderLoader, EyesAreSkinnedToTheirJoints) {
  auto m = dubravka();
  for (const char* name : {"h_L_eye", "h_R_eye"}) {
    int node = m->find_node(name);
    ASSERT_GE(node, 0);
    const Node& n = m->nodes[node];
    ASSERT_GE(n.skin, 0);
    const auto& p = m->meshes[n.mesh].primitives[0];
    std::set<std::string> joints;
    for (std::size_t k = 0; k < p.joints.size(); ++k)
      for (int c = 0; c < 4; ++c)
        if (p.weights[k][c] > 0.5f) joints.insert(m->nodes[m->skins[n.skin].joints[p.joints[k][c]]].name);
    EXPECT_TRUE(joints.count(std::string(name) == "h_L_eye" ? "LeftEye" : "RightEye")) << name;
  }
}

TEST(RenderLoader, VisitorsAndRobot) {
  for (const char* f : {"characters/visitors/White_M_1_Casual.glb", "characters/visitors/Black_M_1_Casual.glb",
                        "characters/visitors/Asian_F_1_Casual.glb", "characters/robot_expressive/RobotExpressive.glb"}) {
    Model m = load_model(assets() / f);
    EXPECT_GT(m.triangle_count(), 1000u) << f;
    EXPECT_GT(m.rest_max.y - m.rest_min.y, 0.5f) << f;
  }
}

TEST(RenderLoader, UnsupportedRequiredExtensionsAreNamed) {
  Triangle t;
  t.j["extensionsUsed"] = {"KHR_draco_mesh_compression", "EXT_meshopt_compression"};
  t.j["extensionsRequired"] = {"KHR_draco_mesh_compression", "EXT_meshopt_compression"};
  std::string e = error_of([&] { t.load(); });
  EXPECT_NE(e.find("requires unsupported glTF extensions"), std::string::npos) << e;
  EXPECT_NE(e.find("KHR_draco_mesh_compression"), std::string::npos) << e;
  EXPECT_NE(e.find("EXT_meshopt_compression"), std::string::npos) << e;
}

TEST(RenderLoader, UnknownOptionalExtensionIsAWarning) {
  Triangle t;
  t.j["extensionsUsed"] = {"KHR_materials_sheen"};
  Model m = t.load();
  ASSERT_FALSE(m.warnings.empty());
  EXPECT_NE(m.warnings[0].find("KHR_materials_sheen"), std::string::npos);
}

TEST(RenderLoader, TruncatedGlb) {
  auto bytes = read_bytes(test::dubravka_glb());
  ASSERT_GT(bytes.size(), 100000u);
  for (std::size_t cut : {std::size_t(0), std::size_t(7), std::size_t(16), std::size_t(1000), bytes.size() / 2, bytes.size() - 1}) {
    std::vector<std::uint8_t> part(bytes.begin(), bytes.begin() + cut);
    std::string e = error_of([&] { load_model_from_memory(part, "cut.glb"); });
    EXPECT_TRUE(e.find("truncated") != std::string::npos || e.find("shorter than") != std::string::npos) << cut << ": " << e;
  }
}

TEST(RenderLoader, NotAGlb) {
  std::vector<std::uint8_t> text = {'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd', '!', '!'};
  EXPECT_NE(error_of([&] { load_model_from_memory(text, "x.glb"); }).find("not a glb"), std::string::npos);
  auto bytes = make_glb(json::object(), {});
  bytes[4] = 1;  // version 1
  EXPECT_NE(error_of([&] { load_model_from_memory(bytes, "v1.glb"); }).find("version 1"), std::string::npos);
  EXPECT_NE(error_of([] { load_model("/nonexistent/dir/none.glb"); }).find("cannot open"), std::string::npos);
}

TEST(RenderLoader, BadJson) {
  std::string junk = "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [";
  std::vector<std::uint8_t> bytes;
  bytes.insert(bytes.end(), {'g', 'l', 'T', 'F'});
  put_u32(bytes, 2);
  put_u32(bytes, std::uint32_t(20 + junk.size()));
  put_u32(bytes, std::uint32_t(junk.size()));
  put_u32(bytes, 0x4E4F534A);
  bytes.insert(bytes.end(), junk.begin(), junk.end());
  EXPECT_NE(error_of([&] { load_model_from_memory(bytes, "bad.glb"); }).find("does not parse"), std::string::npos);
}

TEST(RenderLoader, OutOfRangeIndicesAndViews) {
  {
    Triangle t;
    t.bin[36] = 9;  // index 9 of 3 vertices
    EXPECT_NE(error_of([&] { t.load(); }).find("has index 9"), std::string::npos);
  }
  {
    Triangle t;
    t.j["accessors"][0]["count"] = 30;
    std::string e = error_of([&] { t.load(); });
    EXPECT_FALSE(e == "(no error)") << e;
  }
  {
    Triangle t;
    t.j["meshes"][0]["primitives"][0]["material"] = 4;
    EXPECT_NE(error_of([&] { t.load(); }).find("material 4"), std::string::npos);
  }
  {
    Triangle t;
    t.j["nodes"] = json::parse(R"([{"name": "a", "mesh": 0, "children": [1]}, {"name": "b", "children": [0]}])");
    std::string e = error_of([&] { t.load(); });
    EXPECT_TRUE(e.find("more than one parent") != std::string::npos || e.find("cycle") != std::string::npos) << e;
  }
}

std::string base64(const std::vector<std::uint8_t>& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < in.size(); i += 3) {
    std::uint32_t v = std::uint32_t(in[i]) << 16;
    if (i + 1 < in.size()) v |= std::uint32_t(in[i + 1]) << 8;
    if (i + 2 < in.size()) v |= in[i + 2];
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += i + 1 < in.size() ? t[(v >> 6) & 63] : '=';
    out += i + 2 < in.size() ? t[v & 63] : '=';
  }
  return out;
}

TEST(RenderLoader, MissingTextureFile) {
  Triangle t;
  t.j["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(t.bin);
  t.j["images"] = json::parse(R"([{"uri": "textures/missing_skin.png"}])");
  t.j["textures"] = json::parse(R"([{"source": 0}])");
  t.j["materials"] = json::parse(R"([{"name": "skin", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}])");
  t.j["meshes"][0]["primitives"][0]["material"] = 0;
  auto dir = std::filesystem::temp_directory_path() / "dubravka_render_missing_texture";
  std::filesystem::create_directories(dir);
  auto file = dir / "character.gltf";
  std::ofstream(file) << t.j.dump();
  std::string e = error_of([&] { load_model(file); });
  EXPECT_NE(e.find("missing_skin.png"), std::string::npos) << e;
  EXPECT_NE(e.find("character.gltf"), std::string::npos) << e;
}

TEST(RenderLoader, UndecodableEmbeddedImage) {
  Triangle t;
  std::size_t at = t.bin.size();
  for (int i = 0; i < 64; ++i) t.bin.push_back(std::uint8_t(i * 37));
  t.j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", 64}});
  t.j["buffers"][0]["byteLength"] = t.bin.size();
  t.j["images"] = json::parse(R"([{"name": "face", "bufferView": 2, "mimeType": "image/png"}])");
  t.j["textures"] = json::parse(R"([{"source": 0}])");
  t.j["materials"] = json::parse(R"([{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}])");
  t.j["meshes"][0]["primitives"][0]["material"] = 0;
  std::string e = error_of([&] { t.load(); });
  EXPECT_NE(e.find("image 0"), std::string::npos) << e;
}

TEST(RenderLoader, SparseMorphTargetsAndRenormalisedWeights) {
  Triangle t;
  // Sparse morph: vertices 2 and 0 move (indices deliberately unsorted), no base buffer view.
  std::size_t at = t.bin.size();
  append<std::uint16_t>(t.bin, {2, 0});
  append<float>(t.bin, {0, 0, 0.5f, 0, 0, -0.25f});
  // JOINTS_0 (ubyte) and WEIGHTS_0 that do not sum to 1.
  std::size_t joints_at = t.bin.size();
  append<std::uint8_t>(t.bin, {0, 1, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0});
  std::size_t weights_at = t.bin.size();
  append<float>(t.bin, {0.5f, 0.5f, 0, 0, 2, 0, 0, 0, 0.2f, 0.6f, 0, 0});
  t.j["buffers"][0]["byteLength"] = t.bin.size();
  t.j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", 4}});
  t.j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", at + 4}, {"byteLength", 24}});
  t.j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", joints_at}, {"byteLength", 12}});
  t.j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", weights_at}, {"byteLength", 48}});
  t.j["accessors"].push_back(json::parse(R"({"componentType": 5126, "count": 3, "type": "VEC3",
      "sparse": {"count": 2, "indices": {"bufferView": 2, "componentType": 5123}, "values": {"bufferView": 3}}})"));
  t.j["accessors"].push_back(json::parse(R"({"bufferView": 4, "componentType": 5121, "count": 3, "type": "VEC4"})"));
  t.j["accessors"].push_back(json::parse(R"({"bufferView": 5, "componentType": 5126, "count": 3, "type": "VEC4"})"));
  auto& prim = t.j["meshes"][0]["primitives"][0];
  prim["targets"] = json::parse(R"([{"POSITION": 2}])");
  prim["attributes"]["JOINTS_0"] = 3;
  prim["attributes"]["WEIGHTS_0"] = 4;
  t.j["meshes"][0]["extras"] = json::parse(R"({"targetNames": ["push"]})");
  t.j["nodes"] = json::parse(R"([{"name": "tri", "mesh": 0, "skin": 0}, {"name": "j0", "children": [2]}, {"name": "j1"}])");
  t.j["scenes"][0]["nodes"] = {0, 1};
  t.j["skins"] = json::parse(R"([{"joints": [1, 2]}])");
  Model m = t.load();
  const auto& p = m.meshes[0].primitives[0];
  ASSERT_EQ(p.targets.size(), 1u);
  EXPECT_EQ(p.targets[0].name, "push");
  ASSERT_EQ(p.targets[0].vertices, (std::vector<std::uint32_t>{0, 2}));
  EXPECT_FLOAT_EQ(p.targets[0].deltas[0].z, -0.25f);
  EXPECT_FLOAT_EQ(p.targets[0].deltas[1].z, 0.5f);
  EXPECT_FLOAT_EQ(p.weights[0].x, 0.5f);
  EXPECT_FLOAT_EQ(p.weights[1].x, 1.0f);
  EXPECT_NEAR(p.weights[2].x, 0.75f, 1e-6f);  // 0.6 / 0.8, largest first
  EXPECT_EQ(p.joints[2].x, 1);
  ASSERT_EQ(m.morph_index.count("push"), 1u);

  // A sparse index past the end is an error, not a write out of bounds.
  t.bin[at] = 7;
  EXPECT_NE(error_of([&] { t.load(); }).find("refers to element 7"), std::string::npos);
}

}  // namespace
}  // namespace dubravka::render
