#pragma once
// Reading glTF accessors out of tinygltf's buffers, every index and byte range checked: a bad file is a
// LoadError naming the file and the element, never a read past a buffer (used by model.cpp and model_prepare.cpp).
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "dubravka/render/model.hpp"
#include "gltf.hpp"

namespace dubravka::render::gltf_read {

inline constexpr std::size_t kMaxElements = 1u << 24;  // per accessor

[[noreturn]] inline void fail(const std::string& source, const std::string& what) { throw LoadError(source + ": " + what); }

// ---- accessors ---------------------------------------------------------------------------------------

inline int component_size(int type) {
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

inline int component_count(int type) {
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

inline double read_component(const std::uint8_t* p, int type, bool normalized) {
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
    return elements<float>(a, index, what, a.normalized, [](double v) { return float(v); }, [](float v) { return v; });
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
    return elements<std::uint32_t>(
        a, index, what, false, [](double v) { return v < 0 ? 0u : std::uint32_t(v); },
        [](float v) { return std::uint32_t(std::max(0.0f, v)); });
  }

  // Every element of an accessor: from its buffer view (components read with `normalized` and converted
  // by `dense`), then its sparse values over them (converted by `sparse_value`).
  template <typename T, typename Dense, typename Sparse>
  std::vector<T> elements(const tinygltf::Accessor& a, int index, const std::string& what, bool normalized, Dense dense,
                          Sparse sparse_value) const {
    int n = component_count(a.type);
    int cs = component_size(a.componentType);
    std::vector<T> out(a.count * n, T(0));
    if (a.bufferView >= 0) {
      Range r = view_range(a.bufferView, a.byteOffset, a.count, std::size_t(cs) * n, what);
      for (std::size_t i = 0; i < a.count; ++i)
        for (int c = 0; c < n; ++c) out[i * n + c] = dense(read_component(r.data + i * r.stride + c * cs, a.componentType, normalized));
    } else if (!a.sparse.isSparse) {
      fail(source_, what + ": accessor " + std::to_string(index) + " has neither a buffer view nor sparse values");
    }
    if (a.sparse.isSparse) {
      std::vector<std::uint32_t> idx;
      std::vector<float> values;
      sparse(a, index, what, idx, values);
      for (std::size_t k = 0; k < idx.size(); ++k)
        for (int c = 0; c < n; ++c) out[std::size_t(idx[k]) * n + c] = sparse_value(values[k * n + c]);
    }
    return out;
  }

  std::size_t count(int index, const std::string& what) const { return accessor(index, what).count; }

 private:
  const tinygltf::Model& m_;
  const std::string& source_;
};

}  // namespace dubravka::render::gltf_read
