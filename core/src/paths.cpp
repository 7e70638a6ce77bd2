#include "dubravka/core/paths.hpp"

#include <cstdlib>

namespace dubravka {

namespace {
std::filesystem::path from_env(const char* name, const char* fallback) {
  const char* value = std::getenv(name);
  return (value && *value) ? std::filesystem::path(value) : std::filesystem::path(fallback);
}
}  // namespace

std::filesystem::path shared_dir() { return from_env("DUBRAVKA_SHARED", DUBRAVKA_DEFAULT_SHARED_DIR).lexically_normal(); }
std::filesystem::path shared_assets_dir() { return shared_dir() / "assets"; }
std::filesystem::path project_dir() { return from_env("DUBRAVKA_HOME", DUBRAVKA_SOURCE_DIR); }

}  // namespace dubravka
