// Meshes and the rest-pose preparation of a loaded glTF model (see model_prepare.hpp).
#include "model_prepare.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <glm/gtc/type_ptr.hpp>
#include <glm/gtx/matrix_decompose.hpp>

#include "lod.hpp"

namespace dubravka::render {

using namespace gltf_read;

namespace {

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

void convert_meshes(const tinygltf::Model& g, const Reader& rd, const std::string& source, Model& model) {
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
}

void prepare_model(Model& model, const LoadOptions& options) {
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
      fail(model.source, "mesh '" + model.meshes[node.mesh].name + "' uses joint " + std::to_string(max_joint) + " but skin " +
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
}

}  // namespace dubravka::render
