#pragma once
// Finds where a value sits in JSON text, so that checks made after parsing can still name a line.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dubravka {

// One step of a path: an object key or an array index.
struct JsonStep {
  std::string key;
  std::size_t index = 0;
  bool is_index = false;
};

// Byte offset of the value at `path` in valid JSON `text`; nullopt when absent (or the text invalid).
std::optional<std::size_t> locate_json_value(std::string_view text, const std::vector<JsonStep>& path);

}  // namespace dubravka
