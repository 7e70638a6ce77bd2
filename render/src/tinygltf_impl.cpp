// The one translation unit that compiles tinygltf (header-only, Debian's libtinygltf-dev) and the stb image
// decoder and writer it includes (libstb-dev). Nothing else in the project defines these.
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define TINYGLTF_IMPLEMENTATION
#include <tiny_gltf.h>
