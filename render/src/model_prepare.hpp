#pragma once
// The second half of loading a glTF file: meshes (vertices, indices, skin weights, morph targets, normals
// and tangents where the file has none), then the preparation the renderer needs (every skinned node's
// joints inside its skin, the morph-name index, rest-pose bounds and joint boxes, levels of detail).
#include <string>

#include "dubravka/render/model.hpp"
#include "gltf_accessors.hpp"

namespace dubravka::render {

void convert_meshes(const tinygltf::Model& g, const gltf_read::Reader& rd, const std::string& source, Model& model);
void prepare_model(Model& model, const LoadOptions& options);

}  // namespace dubravka::render
