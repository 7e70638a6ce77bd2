#include "dubravka/perception/user_areas.hpp"

#include <cctype>
#include <cmath>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace dubravka::perception {
namespace {

std::string trim(std::string_view s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return std::string(s.substr(a, b - a));
}

bool valid_name(const std::string& name) {
  if (name.empty() || name.size() > 32) return false;
  for (char c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') return false;
  return true;
}

// One coordinate: whole pixels, or a percentage of `extent`.
int coordinate(const std::string& text, int extent, const std::string& where) {
  const std::string t = trim(text);
  if (t.empty()) throw std::invalid_argument(where + ": a number is missing");
  const bool percent = t.back() == '%';
  const std::string digits = percent ? trim(t.substr(0, t.size() - 1)) : t;
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(digits, &used);
  } catch (const std::exception&) {
    throw std::invalid_argument(where + ": '" + t + "' is not a number");
  }
  if (used != digits.size() || !std::isfinite(v)) throw std::invalid_argument(where + ": '" + t + "' is not a number");
  if (percent) {
    if (v < 0 || v > 100) throw std::invalid_argument(where + ": " + t + " is not within 0%..100%");
    return static_cast<int>(std::lround(v / 100.0 * extent));
  }
  if (v != std::floor(v) || std::abs(v) > 1e6) throw std::invalid_argument(where + ": '" + t + "' is not a whole number of pixels");
  return static_cast<int>(v);
}

void check(std::vector<UserArea>& areas, int width, int height) {
  if (areas.empty()) throw std::invalid_argument("no user area given");
  std::set<std::string> names;
  for (const auto& a : areas) {
    if (!valid_name(a.name)) throw std::invalid_argument("area name '" + a.name + "' must be 1-32 letters, digits, '_' or '-'");
    if (!names.insert(a.name).second) throw std::invalid_argument("area '" + a.name + "' is given twice");
    const Rect& r = a.rect;
    if (r.width <= 0 || r.height <= 0) throw std::invalid_argument("area '" + a.name + "' is empty");
    if (width > 0 && height > 0 &&
        (r.x < 0 || r.y < 0 || static_cast<long>(r.x) + r.width > width || static_cast<long>(r.y) + r.height > height))
      throw std::invalid_argument("area '" + a.name + "' [" + std::to_string(r.x) + ", " + std::to_string(r.y) + ", " +
                                  std::to_string(r.width) + ", " + std::to_string(r.height) + "] is not inside the " +
                                  std::to_string(width) + "x" + std::to_string(height) + " frame");
  }
}

std::vector<UserArea> parse_json(std::string_view text, int width, int height) {
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded()) throw std::invalid_argument("the areas are not valid JSON");
  if (!j.is_object()) throw std::invalid_argument("the areas must be a JSON object {\"left\": [x, y, w, h], ...}");
  std::vector<UserArea> areas;
  for (auto it = j.begin(); it != j.end(); ++it) {
    const auto& v = it.value();
    if (!v.is_array() || v.size() != 4) throw std::invalid_argument("area '" + it.key() + "' must be [x, y, width, height]");
    int c[4];
    for (int k = 0; k < 4; ++k) {
      if (!v[static_cast<std::size_t>(k)].is_number_integer())
        throw std::invalid_argument("area '" + it.key() + "': every value must be a whole number of pixels");
      const auto n = v[static_cast<std::size_t>(k)].get<long long>();
      if (n < -1000000 || n > 1000000) throw std::invalid_argument("area '" + it.key() + "': value out of range");
      c[k] = static_cast<int>(n);
    }
    areas.push_back({it.key(), Rect{c[0], c[1], c[2], c[3]}});
  }
  check(areas, width, height);
  return areas;
}

}  // namespace

std::vector<UserArea> default_areas(int width, int height) {
  return {{"left", Rect{0, 0, width / 2, height}}, {"right", Rect{width / 2, 0, width - width / 2, height}}};
}

std::vector<UserArea> parse_areas(std::string_view text, int width, int height) {
  const std::string t = trim(text);
  if (t.empty() || t == "halves") {
    if (width <= 0 || height <= 0) throw std::invalid_argument("'halves' needs the frame size");
    auto areas = default_areas(width, height);
    check(areas, width, height);  // a frame 1 pixel wide has no two halves
    return areas;
  }
  if (t.front() == '{') return parse_json(t, width, height);
  std::vector<UserArea> areas;
  std::size_t pos = 0;
  int index = 0;
  while (pos <= t.size()) {
    std::size_t end = t.find(';', pos);
    if (end == std::string::npos) end = t.size();
    const std::string entry = trim(std::string_view(t).substr(pos, end - pos));
    pos = end + 1;
    ++index;
    if (entry.empty()) {
      if (end == t.size()) break;
      continue;
    }
    const std::string where = "area " + std::to_string(index);
    const std::size_t eq = entry.find_first_of("=:");
    if (eq == std::string::npos) throw std::invalid_argument(where + " ('" + entry + "'): expected name=x,y,width,height");
    UserArea a;
    a.name = trim(entry.substr(0, eq));
    std::vector<std::string> parts;
    std::string rest = entry.substr(eq + 1);
    std::size_t p = 0;
    while (true) {
      const std::size_t c = rest.find(',', p);
      parts.push_back(rest.substr(p, c == std::string::npos ? std::string::npos : c - p));
      if (c == std::string::npos) break;
      p = c + 1;
    }
    if (parts.size() != 4) throw std::invalid_argument(where + " ('" + a.name + "'): expected 4 numbers x,y,width,height, got " + std::to_string(parts.size()));
    const bool percent = rest.find('%') != std::string::npos;
    if (percent && (width <= 0 || height <= 0)) throw std::invalid_argument(where + ": percentages need the frame size");
    a.rect.x = coordinate(parts[0], width, where + " x");
    a.rect.y = coordinate(parts[1], height, where + " y");
    a.rect.width = coordinate(parts[2], width, where + " width");
    a.rect.height = coordinate(parts[3], height, where + " height");
    areas.push_back(a);
    if (end == t.size()) break;
  }
  check(areas, width, height);
  return areas;
}

std::string format_areas(const std::vector<UserArea>& areas) {
  std::string out;
  for (const auto& a : areas) {
    if (!out.empty()) out += ";";
    out += a.name + "=" + std::to_string(a.rect.x) + "," + std::to_string(a.rect.y) + "," + std::to_string(a.rect.width) +
           "," + std::to_string(a.rect.height);
  }
  return out;
}

}  // namespace dubravka::perception
