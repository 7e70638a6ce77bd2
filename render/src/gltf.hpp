#pragma once
// Private: tinygltf with the project's settings (stb from libstb-dev, nlohmann json).
#include <stb_image.h>
#include <tiny_gltf.h>
