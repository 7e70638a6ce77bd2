// Which monitor a fullscreen window opens on: plain logic over the names GLFW gives, so that it can be
// tested without a display.
#include <algorithm>
#include <cctype>

#include "dubravka/render/context.hpp"

namespace dubravka::render {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

}  // namespace

int choose_monitor(const std::vector<std::string>& names, const std::string& wanted, std::string* warning) {
  if (warning) warning->clear();
  if (names.empty()) {
    if (warning) *warning = "no monitor is connected";
    return -1;
  }
  if (wanted.empty() || wanted == "primary") return 0;
  const bool number = std::all_of(wanted.begin(), wanted.end(), [](unsigned char c) { return std::isdigit(c); });
  if (number) {
    const unsigned long n = wanted.size() < 6 ? std::stoul(wanted) : 0;
    if (n >= 1 && n <= names.size()) return static_cast<int>(n - 1);
  } else {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == wanted) return static_cast<int>(i);
    for (std::size_t i = 0; i < names.size(); ++i)
      if (lower(names[i]).find(lower(wanted)) != std::string::npos) return static_cast<int>(i);
  }
  if (warning) {
    std::string there;
    for (std::size_t i = 0; i < names.size(); ++i) there += (i ? ", " : "") + std::to_string(i + 1) + " '" + names[i] + "'";
    *warning = "monitor '" + wanted + "' is not connected (there: " + there + "): using the primary one, '" + names[0] + "'";
  }
  return 0;
}

}  // namespace dubravka::render
