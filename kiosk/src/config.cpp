// The kiosk's configuration file: parsed with nlohmann-json, every field checked with the line it
// stands on (core's locate_json_value finds it in the text), unknown fields refused.
#include "dubravka/kiosk/config.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <tuple>

#include <nlohmann/json.hpp>

#include "dubravka/asr/recognizer.hpp"
#include "dubravka/core/json_locate.hpp"
#include "dubravka/core/paths.hpp"

namespace dubravka::kiosk {
namespace {

using json = nlohmann::json;
using Path = std::vector<JsonStep>;

Path key(Path at, const std::string& k) {
  at.push_back({k, 0, false});
  return at;
}
Path index(Path at, std::size_t i) {
  at.push_back({"", i, true});
  return at;
}
std::string path_string(const Path& at) {
  std::string s;
  for (const auto& step : at) s += step.is_index ? "[" + std::to_string(step.index) + "]" : (s.empty() ? "" : ".") + step.key;
  return s.empty() ? "(top)" : s;
}

class Reader {
 public:
  Reader(std::string_view text, std::filesystem::path file) : text_(text), file_(std::move(file)) {}

  int line_of(const Path& at) const {
    const auto off = locate_json_value(text_, at);
    return off ? line_column_at(text_, *off).first : 0;
  }
  void error(const Path& at, const std::string& reason) { errors.push_back({file_, line_of(at), 0, path_string(at) + ": " + reason}); }

  // An object whose keys must all be in `known`.
  bool object(const json& j, const Path& at, const std::set<std::string>& known) {
    if (!j.is_object()) {
      error(at, "must be an object {...}");
      return false;
    }
    for (const auto& [k, v] : j.items())
      if (!known.count(k)) {
        std::string names;
        for (const auto& n : known) names += (names.empty() ? "" : ", ") + n;
        error(key(at, k), "unknown field '" + k + "' (known here: " + names + ")");
      }
    return true;
  }
  bool string(const json& obj, const Path& at, const char* k, std::string& out, bool required = false, bool empty_ok = false) {
    const auto it = obj.find(k);
    if (it == obj.end()) {
      if (required) error(at, std::string("missing field '") + k + "'");
      return false;
    }
    if (!it->is_string()) return error(key(at, k), "must be a string"), false;
    if (!empty_ok && it->get_ref<const std::string&>().empty()) return error(key(at, k), "must not be empty"), false;
    out = it->get<std::string>();
    return true;
  }
  bool boolean(const json& obj, const Path& at, const char* k, bool& out) {
    const auto it = obj.find(k);
    if (it == obj.end()) return false;
    if (!it->is_boolean()) return error(key(at, k), "must be true or false"), false;
    out = it->get<bool>();
    return true;
  }
  bool number(const json& obj, const Path& at, const char* k, double& out, double lo, double hi) {
    const auto it = obj.find(k);
    if (it == obj.end()) return false;
    if (!it->is_number()) return error(key(at, k), "must be a number"), false;
    const double v = it->get<double>();
    if (!(v >= lo && v <= hi)) {
      std::ostringstream s;
      s << v << " is outside [" << lo << ", " << hi << "]";
      return error(key(at, k), s.str()), false;
    }
    out = v;
    return true;
  }
  bool integer(const json& obj, const Path& at, const char* k, int& out, int lo, int hi) {
    const auto it = obj.find(k);
    if (it == obj.end()) return false;
    if (!it->is_number_integer()) return error(key(at, k), "must be a whole number"), false;
    const auto v = it->get<long long>();
    if (v < lo || v > hi) return error(key(at, k), std::to_string(v) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]"), false;
    out = static_cast<int>(v);
    return true;
  }
  // A path relative to the configuration file's folder.
  std::filesystem::path resolve(const std::string& p) const {
    if (p.empty()) return {};
    const std::filesystem::path path(p);
    return path.is_absolute() || file_.empty() ? path : file_.parent_path() / path;
  }

  std::vector<Diagnostic> errors;

 private:
  std::string_view text_;
  std::filesystem::path file_;
};

bool all_digits(const std::string& s) { return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos; }

// A camera source named by what stays put: /dev/v4l/by-id or by-path links, libcamera ids, files.
void check_camera_source(Reader& r, const Path& at, CameraConfig& c) {
  const std::string& s = c.source;
  std::string dev = s.starts_with("v4l2:") ? s.substr(5) : s;
  if (dev.starts_with("/dev/video"))
    r.error(key(at, "source"), "'" + s + "' is numbered in the order the system finds cameras, which changes across reboots and replugging: "
                               "name it by its /dev/v4l/by-id/... or /dev/v4l/by-path/... link (ls -l /dev/v4l/by-id)");
  else if (s.starts_with("device:") && all_digits(s.substr(7)))
    r.error(key(at, "source"), "'" + s + "' is a device number, which changes across reboots: use v4l2:/dev/v4l/by-id/... or libcamera:<id>");
  else if (s.starts_with("file:") || s.starts_with("loop:") || s.starts_with("device:") || s.starts_with("v4l2:") || s.starts_with("libcamera"))
    ;
  else if (!s.starts_with("/dev/"))
    r.error(key(at, "source"), "'" + s + "': expected v4l2:/dev/v4l/by-id/..., libcamera:<id>, file:VIDEO or loop:VIDEO");
  // Files relative to the configuration's folder.
  for (std::string prefix : {"file:", "loop:", "device:"})
    if (s.starts_with(prefix) && s.size() > prefix.size() && s[prefix.size()] != '/' && !s.substr(prefix.size()).starts_with("rtsp") &&
        !s.substr(prefix.size()).starts_with("http"))
      c.source = prefix + r.resolve(s.substr(prefix.size())).string();
}

void parse_areas(Reader& r, const json& j, const Path& at, CameraConfig& c) {
  if (!j.is_object() || j.empty()) return r.error(at, "must be {\"left\": [x, y, width, height], \"right\": [...]}");
  for (const auto& [name, rect] : j.items()) {
    const Path where = key(at, name);
    if (name != "left" && name != "right") {
      r.error(where, "area '" + name + "': must be left or right");
      continue;
    }
    bool ok = rect.is_array() && rect.size() == 4;
    Rect box;
    int* v[] = {&box.x, &box.y, &box.width, &box.height};
    for (std::size_t k = 0; ok && k < 4; ++k) {
      if (!rect[k].is_number_integer() || rect[k].get<long long>() < 0 || rect[k].get<long long>() > 100000) ok = false;
      else *v[k] = static_cast<int>(rect[k].get<long long>());
    }
    if (!ok || box.width <= 0 || box.height <= 0) {
      r.error(where, "must be [x, y, width, height] in whole pixels, width and height above 0");
      continue;
    }
    c.areas.push_back({name, box});
  }
}

void parse_cameras(Reader& r, const json& j, const Path& at, KioskConfig& config) {
  if (!j.is_array()) return r.error(at, "must be a list of cameras [{\"source\": ...}, ...]");
  if (j.size() > 2) r.error(at, "the kiosk has two cameras at most, not " + std::to_string(j.size()));
  std::set<std::string> ids;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const Path here = index(at, i);
    CameraConfig c;
    c.line = r.line_of(here);
    c.id = i == 0 ? "front" : "camera" + std::to_string(i);
    if (!r.object(j[i], here, {"id", "source", "width", "height", "fps", "areas"})) continue;
    r.string(j[i], here, "id", c.id);
    if (!ids.insert(c.id).second) r.error(key(here, "id"), "camera id '" + c.id + "' is used twice");
    if (r.string(j[i], here, "source", c.source, true)) check_camera_source(r, here, c);
    r.integer(j[i], here, "width", c.width, 16, 8192);
    r.integer(j[i], here, "height", c.height, 16, 8192);
    r.number(j[i], here, "fps", c.fps, 1, 240);
    if (const auto a = j[i].find("areas"); a != j[i].end()) parse_areas(r, *a, key(here, "areas"), c);
    for (const auto& a : c.areas)
      if (a.rect.x + a.rect.width > c.width || a.rect.y + a.rect.height > c.height)
        r.error(key(key(here, "areas"), a.name), "reaches outside the " + std::to_string(c.width) + "x" + std::to_string(c.height) + " frame");
    config.cameras.push_back(std::move(c));
  }
}

void parse_microphones(Reader& r, const json& j, const Path& at, KioskConfig& config) {
  if (!j.is_array()) return r.error(at, "must be a list of microphones [{\"area\": \"left\", \"device\": ...}, ...]");
  std::set<std::string> areas;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const Path here = index(at, i);
    MicrophoneConfig m;
    m.line = r.line_of(here);
    if (!r.object(j[i], here, {"area", "device", "channel", "file", "loop"})) continue;
    if (r.string(j[i], here, "area", m.area, true)) {
      if (m.area != "left" && m.area != "right") r.error(key(here, "area"), "'" + m.area + "': must be left or right");
      else if (!areas.insert(m.area).second) r.error(key(here, "area"), "two microphones serve area '" + m.area + "'");
    }
    const bool has_device = r.string(j[i], here, "device", m.device);
    std::string file;
    const bool has_file = r.string(j[i], here, "file", file);
    if (has_device && has_file) r.error(here, "give either 'device' or 'file', not both");
    if (has_device && all_digits(m.device))
      r.error(key(here, "device"), "'" + m.device + "' is a device number, which changes when cards are added: give (a part of) its name (dubravka asr --list-devices)");
    m.file = r.resolve(file);
    if (!r.integer(j[i], here, "channel", m.channel, 0, 63) && has_file) m.channel = -1;  // a file's channels mixed
    r.boolean(j[i], here, "loop", m.loop);
    if (m.loop && !has_file) r.error(key(here, "loop"), "only a 'file' microphone loops");
    config.microphones.push_back(std::move(m));
  }
}

// The recognizer's thresholds by the names `dubravka asr --asr-option` takes; the recognizer's own
// defaults stand for any not given.
void parse_recognizer(Reader& r, const json& j, const Path& at, KioskConfig& c) {
  if (!j.is_object()) return r.error(at, "must be an object {\"NAME\": number, ...} (asr/README.md names them)");
  for (const auto& [name, value] : j.items()) {
    if (!value.is_number()) {
      r.error(key(at, name), "must be a number");
      continue;
    }
    std::ostringstream setting;
    setting.precision(17);
    setting << name << "=" << value.get<double>();
    try {
      asr::RecognizerOptions checked;
      asr::set_recognizer_option(checked, setting.str());
      c.recognizer_settings.push_back(name + "=" + value.dump());
    } catch (const std::invalid_argument&) {
      std::string names;
      for (const auto& n : asr::recognizer_option_names()) names += (names.empty() ? "" : ", ") + n;
      r.error(key(at, name), "unknown recognizer option '" + name + "' (known: " + names + ")");
    }
  }
}

void parse_top(Reader& r, const json& j, KioskConfig& c) {
  const Path top;
  if (!r.object(j, top, {"format", "version", "cameras", "microphones", "loudspeaker", "screen", "character", "voice", "script",
                         "log_folder", "recording", "health_interval_s", "recognizer"}))
    return;
  std::string format;
  if (r.string(j, top, "format", format, true) && format != kConfigFormat)
    r.error(key(top, "format"), "'" + format + "': must be \"" + std::string(kConfigFormat) + "\"");
  int version = 0;
  if (!j.contains("version")) r.error(top, "missing field 'version'");
  else if (r.integer(j, top, "version", version, 0, 1000) && version != 1) r.error(key(top, "version"), "version " + std::to_string(version) + " is not known (1 is)");
  if (const auto it = j.find("cameras"); it != j.end()) parse_cameras(r, *it, key(top, "cameras"), c);
  if (const auto it = j.find("microphones"); it != j.end()) parse_microphones(r, *it, key(top, "microphones"), c);
  if (const auto it = j.find("loudspeaker"); it != j.end()) {
    const Path at = key(top, "loudspeaker");
    if (r.object(*it, at, {"enabled", "device"})) {
      r.boolean(*it, at, "enabled", c.loudspeaker);
      if (r.string(*it, at, "device", c.loudspeaker_device) && all_digits(c.loudspeaker_device))
        r.error(key(at, "device"), "'" + c.loudspeaker_device + "' is a device number: give (a part of) its name");
    }
  }
  if (const auto it = j.find("screen"); it != j.end()) {
    const Path at = key(top, "screen");
    if (r.object(*it, at, {"mode", "monitor", "size", "inset", "health_overlay"})) {
      if (r.string(*it, at, "mode", c.screen) && c.screen != "window" && c.screen != "fullscreen" && c.screen != "none")
        r.error(key(at, "mode"), "'" + c.screen + "': must be window, fullscreen or none");
      if (r.string(*it, at, "monitor", c.monitor) && !valid_monitor(c.monitor))
        r.error(key(at, "monitor"), "'" + c.monitor + "': must be primary, a number from 1 (1: the primary) or a part of the monitor's name");
      if (r.string(*it, at, "size", c.size)) {
        int w = 0, h = 0;
        char x = 0, extra = 0;
        std::istringstream in(c.size);
        if (!(in >> w >> x >> h) || x != 'x' || (in >> extra) || w < 64 || h < 64 || w > 7680 || h > 4320)
          r.error(key(at, "size"), "'" + c.size + "': must be WIDTHxHEIGHT, e.g. 1280x720 (64..7680 x 64..4320)");
      }
      r.boolean(*it, at, "inset", c.inset);
      r.boolean(*it, at, "health_overlay", c.health_overlay);
    }
  }
  if (r.string(j, top, "character", c.character)) {
    std::error_code ec;
    const auto profile = project_dir() / "assets/rigs" / (c.character + ".json");
    if (c.character.find('/') != std::string::npos || !std::filesystem::exists(profile, ec))
      r.error(key(top, "character"), "no rig profile '" + c.character + "' (assets/rigs/<name>.json)");
  }
  r.string(j, top, "voice", c.voice);
  std::string text;
  if (r.string(j, top, "script", text)) c.script = r.resolve(text);
  if (r.string(j, top, "log_folder", text)) c.log_folder = r.resolve(text);
  if (const auto it = j.find("recording"); it != j.end()) {
    const Path at = key(top, "recording");
    if (r.object(*it, at, {"enabled", "folder", "max_minutes"})) {
      r.boolean(*it, at, "enabled", c.record);
      if (r.string(*it, at, "folder", text)) c.record_folder = r.resolve(text);
      r.number(*it, at, "max_minutes", c.record_max_minutes, 0.1, 24 * 60);
      if (c.record && c.record_folder.empty()) r.error(at, "recording is enabled but names no 'folder'");
    }
  }
  r.number(j, top, "health_interval_s", c.health_interval_s, 0.5, 3600);
  if (const auto it = j.find("recognizer"); it != j.end()) parse_recognizer(r, *it, key(top, "recognizer"), c);
  if (c.cameras.empty() && c.microphones.empty()) r.error(top, "names no camera and no microphone: the kiosk would see and hear nothing");
}

}  // namespace

bool valid_monitor(const std::string& m) {
  if (m.find_first_not_of(" \t") == std::string::npos) return false;
  if (m.find_first_not_of("0123456789") == std::string::npos) return m.size() < 6 && std::stoi(m) >= 1;
  return true;
}

KioskConfig parse_kiosk_config(std::string_view text, const std::filesystem::path& file) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    const auto [line, column] = line_column_at(text, e.byte > 0 ? e.byte - 1 : 0);
    std::string what = e.what();
    if (const auto p = what.find("syntax error"); p != std::string::npos) what = what.substr(p);
    throw InputError(Diagnostic{file, line, column, "not valid JSON: " + what});
  } catch (const json::exception& e) {
    // A number too large for a double (found by the fuzzer): the message quotes it, which finds its line.
    std::string what = e.what();
    int line = 0, column = 0;
    if (const auto q = what.find('\''); q != std::string::npos)
      if (const auto q2 = what.find('\'', q + 1); q2 != std::string::npos)
        if (const auto at = text.find(what.substr(q + 1, q2 - q - 1)); at != std::string_view::npos)
          std::tie(line, column) = line_column_at(text, at);
    if (const auto p = what.find("] "); p != std::string::npos) what = what.substr(p + 2);
    throw InputError(Diagnostic{file, line, column, "not usable JSON: " + what});
  }
  Reader r(text, file);
  KioskConfig config;
  config.file = file;
  parse_top(r, j, config);
  if (!r.errors.empty()) throw InputError(std::move(r.errors));
  if (config.script.empty()) config.script = project_dir() / "scripts/dubrovnik.aiml";
  return config;
}

KioskConfig load_kiosk_config(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(Diagnostic{file, 0, 0, "cannot read the configuration file"});
  std::ostringstream text;
  text << in.rdbuf();
  return parse_kiosk_config(text.str(), file);
}

}  // namespace dubravka::kiosk
