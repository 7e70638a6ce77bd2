#pragma once
// Where data lives. Shared assets (characters, speech) are read in place from ../shared, never copied
// into the repository; the folder can be moved with the DUBRAVKA_SHARED environment variable.
#include <filesystem>

namespace dubravka {

// The shared folder: $DUBRAVKA_SHARED, else the one configured at build time.
std::filesystem::path shared_dir();
// shared_dir()/assets.
std::filesystem::path shared_assets_dir();
// The repository's own data (assets/, scripts/, tests/recorded_sessions/): $DUBRAVKA_HOME, else the
// source tree the program was built from.
std::filesystem::path project_dir();

}  // namespace dubravka
