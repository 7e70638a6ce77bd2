#include "dubravka/core/session.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "json_checker.hpp"

namespace dubravka {

using nlohmann::json;
using Path = JsonChecker::Path;

Duration CameraSpec::frame_time(std::int64_t index) const {
  if (!timestamps.empty() && index >= 0 && static_cast<std::size_t>(index) < timestamps.size())
    return start_offset + timestamps[static_cast<std::size_t>(index)];
  return start_offset + from_seconds(static_cast<double>(index) / fps);
}

const UserArea* Session::find_area(std::string_view name) const {
  for (const auto& c : cameras)
    for (const auto& a : c.areas)
      if (a.name == name) return &a;
  return nullptr;
}

namespace {

constexpr double kMaxFps = 240;
constexpr double kMaxOffsetSeconds = 24 * 3600;

std::optional<Duration> offset(JsonChecker& check, const json& obj, const Path& at) {
  auto s = check.number(obj, at, "start_offset_s", false);
  if (!s) return Duration::zero();
  if (*s < 0 || *s > kMaxOffsetSeconds) {
    check.error(at.key("start_offset_s"), "must lie between 0 and 86400 seconds");
    return std::nullopt;
  }
  return from_seconds(*s);
}

std::filesystem::path resolve(const std::filesystem::path& base, const std::string& name) {
  std::filesystem::path p(name);
  return p.is_absolute() ? p : base / p;
}

void parse_areas(JsonChecker& check, const json& areas, const Path& at, CameraSpec& cam) {
  for (const auto& [name, value] : areas.items()) {
    const Path here = at.key(name);
    if (name.empty()) {
      check.error(here, "an area needs a name");
      continue;
    }
    if (!value.is_array() || value.size() != 4 || !std::all_of(value.begin(), value.end(), [](const json& v) {
          return v.is_number_integer();
        })) {
      check.error(here, "must be [x, y, width, height] in whole pixels");
      continue;
    }
    Rect r{value[0].get<int>(), value[1].get<int>(), value[2].get<int>(), value[3].get<int>()};
    if (r.width <= 0 || r.height <= 0) {
      check.error(here, "width and height must be positive");
      continue;
    }
    if (cam.width > 0 && cam.height > 0 &&
        (r.x < 0 || r.y < 0 || r.x + r.width > cam.width || r.y + r.height > cam.height)) {
      check.error(here, "lies outside the " + std::to_string(cam.width) + "x" + std::to_string(cam.height) + " frame");
      continue;
    }
    cam.areas.push_back(UserArea{name, r});
  }
}

void parse_camera(JsonChecker& check, const json& j, const Path& at, const std::filesystem::path& base,
                  std::set<std::string>& ids, Session& session) {
  if (!j.is_object()) {
    check.error(at, "a camera must be an object");
    return;
  }
  CameraSpec cam;
  if (auto id = check.string(j, at, "id")) {
    cam.id = *id;
    if (cam.id.empty()) check.error(at.key("id"), "must not be empty");
    if (!ids.insert(cam.id).second) check.error(at.key("id"), "'" + cam.id + "' is used twice");
  }
  if (auto file = check.string(j, at, "file")) cam.file = resolve(base, *file);
  if (auto fps = check.number(j, at, "fps")) {
    if (*fps <= 0 || *fps > kMaxFps)
      check.error(at.key("fps"), "must lie in (0, 240]");
    else
      cam.fps = *fps;
  }
  for (auto [key, target] : {std::pair{"width", &cam.width}, std::pair{"height", &cam.height}}) {
    if (auto v = check.integer(j, at, key)) {
      if (*v <= 0 || *v > 16384)
        check.error(at.key(key), "must be between 1 and 16384 pixels");
      else
        *target = static_cast<int>(*v);
    }
  }
  if (auto o = offset(check, j, at)) cam.start_offset = *o;
  if (auto ts = check.string(j, at, "timestamps", false)) cam.timestamps_file = resolve(base, *ts);
  if (const json* areas = check.object(j, at, "areas", false)) parse_areas(check, *areas, at.key("areas"), cam);
  session.cameras.push_back(std::move(cam));
}

void parse_microphone(JsonChecker& check, const json& j, const Path& at, const std::filesystem::path& base,
                      std::set<std::string>& ids, Session& session) {
  if (!j.is_object()) {
    check.error(at, "a microphone must be an object");
    return;
  }
  MicrophoneSpec mic;
  if (auto id = check.string(j, at, "id")) {
    mic.id = *id;
    if (mic.id.empty()) check.error(at.key("id"), "must not be empty");
    if (!ids.insert(mic.id).second) check.error(at.key("id"), "'" + mic.id + "' is used twice");
  }
  if (auto file = check.string(j, at, "file")) mic.file = resolve(base, *file);
  if (auto rate = check.integer(j, at, "sample_rate")) {
    if (*rate != kSessionSampleRate)
      check.error(at.key("sample_rate"), "is " + std::to_string(*rate) + " Hz; recordings must be " +
                                             std::to_string(kSessionSampleRate) + " Hz mono");
    else
      mic.sample_rate = static_cast<int>(*rate);
  }
  if (auto area = check.string(j, at, "area")) mic.area = *area;
  if (auto o = offset(check, j, at)) mic.start_offset = *o;
  session.microphones.push_back(std::move(mic));
}

void check_window(JsonChecker& check, const json& j, const Path& at, Duration duration, Expectation& e) {
  auto from = check.number(j, at, "from_s");
  auto to = check.number(j, at, "to_s");
  if (!from || !to) return;
  if (*from < 0 || *to < *from) {
    check.error(at, "the window [from_s, to_s] must satisfy 0 <= from_s <= to_s");
    return;
  }
  e.from = from_seconds(*from);
  e.to = from_seconds(*to);
  if (duration > Duration::zero() && e.from > duration)
    check.error(at.key("from_s"), "starts after the session ends (" + std::to_string(to_seconds(duration)) + " s)");
}

}  // namespace

Session parse_session(std::string_view text, const std::filesystem::path& file) {
  JsonChecker check(text, file);
  Session session;
  session.file = file;
  session.dir = file.parent_path();
  auto doc = check.parse();
  if (!doc) throw InputError(check.errors());
  const Path root;
  if (!doc->is_object()) throw InputError(Diagnostic{file, 1, 1, "session.json must hold a JSON object"});

  auto format = check.string(*doc, root, "format");
  if (format && *format != kSessionFormat)
    check.error(root.key("format"), "is '" + *format + "', expected '" + std::string(kSessionFormat) + "'");
  if (auto version = check.integer(*doc, root, "version"); version && *version != kSessionVersion)
    check.error(root.key("version"), "version " + std::to_string(*version) + " is not supported (this build reads " +
                                         std::to_string(kSessionVersion) + ")");
  session.name = check.string(*doc, root, "name", false).value_or(session.dir.filename().string());
  session.description = check.string(*doc, root, "description", false).value_or("");
  if (auto start = check.string(*doc, root, "start_time")) {
    if (auto t = parse_iso8601(*start))
      session.start = *t;
    else
      check.error(root.key("start_time"), "'" + *start + "' is not an ISO 8601 UTC time such as 2026-12-13T10:00:00Z");
  }
  if (auto d = check.number(*doc, root, "duration_s", false)) {
    if (*d <= 0 || *d > kMaxOffsetSeconds)
      check.error(root.key("duration_s"), "must lie in (0, 86400]");
    else
      session.duration = from_seconds(*d);
  }

  std::set<std::string> camera_ids, mic_ids;
  if (const json* cams = check.array(*doc, root, "cameras", false))
    for (std::size_t i = 0; i < cams->size(); ++i)
      parse_camera(check, (*cams)[i], root.key("cameras").index(i), session.dir, camera_ids, session);
  if (const json* mics = check.array(*doc, root, "microphones", false))
    for (std::size_t i = 0; i < mics->size(); ++i)
      parse_microphone(check, (*mics)[i], root.key("microphones").index(i), session.dir, mic_ids, session);
  if (session.cameras.empty() && session.microphones.empty() && check.ok())
    check.error(root, "a session needs at least one camera or microphone");

  // A microphone serves a user area that some camera defines.
  if (!session.cameras.empty()) {
    for (std::size_t i = 0; i < session.microphones.size(); ++i) {
      const auto& mic = session.microphones[i];
      if (!mic.area.empty() && !session.find_area(mic.area))
        check.error(root.key("microphones").index(i).key("area"), "'" + mic.area + "' is not an area of any camera");
    }
  }
  if (auto expected = check.string(*doc, root, "expected", false)) session.expected = SessionExpectations{resolve(session.dir, *expected), {}, {}};

  if (!check.ok()) throw InputError(check.errors());
  session.warnings = check.warnings();
  return session;
}

SessionExpectations parse_expectations(std::string_view text, const std::filesystem::path& file, Duration duration) {
  JsonChecker check(text, file);
  SessionExpectations out;
  out.file = file;
  auto doc = check.parse();
  if (!doc) throw InputError(check.errors());
  if (!doc->is_object()) throw InputError(Diagnostic{file, 1, 1, "expected.json must hold a JSON object"});
  const Path root;
  if (auto version = check.integer(*doc, root, "version"); version && *version != 1)
    check.error(root.key("version"), "version " + std::to_string(*version) + " is not supported (this build reads 1)");
  for (auto [key, list] : {std::pair{"situations", &out.situations}, std::pair{"actions", &out.actions}}) {
    const json* items = check.array(*doc, root, key, false);
    if (!items) continue;
    for (std::size_t i = 0; i < items->size(); ++i) {
      const Path at = root.key(key).index(i);
      const json& j = (*items)[i];
      if (!j.is_object()) {
        check.error(at, "must be an object with what, from_s and to_s");
        continue;
      }
      Expectation e;
      e.line = check.line_of(at);
      if (auto what = check.string(j, at, "what")) {
        e.what = *what;
        if (e.what.empty()) check.error(at.key("what"), "must not be empty");
      }
      check_window(check, j, at, duration, e);
      e.attributes = json::object();
      for (const auto& [k, v] : j.items())
        if (k != "what" && k != "from_s" && k != "to_s") e.attributes[k] = v;
      list->push_back(std::move(e));
    }
  }
  if (!check.ok()) throw InputError(check.errors());
  return out;
}

namespace {

std::string read_file(const std::filesystem::path& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::error_code ec;
    const bool exists = std::filesystem::exists(path, ec);
    throw InputError(Diagnostic{path, 0, 0, std::string(what) + (exists ? " cannot be read" : " not found")});
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

Session load_session(const std::filesystem::path& dir_or_file, const SessionLoadOptions& options) {
  std::error_code ec;
  const bool names_file = std::filesystem::is_regular_file(dir_or_file, ec) || dir_or_file.extension() == ".json";
  const auto file = names_file ? dir_or_file : dir_or_file / "session.json";
  Session session = parse_session(read_file(file, "session description"), file);
  verify_session_media(session, options);
  // An expected.json beside session.json is used even when session.json does not name it.
  if (!session.expected && std::filesystem::exists(session.dir / "expected.json", ec))
    session.expected = SessionExpectations{session.dir / "expected.json", {}, {}};
  if (session.expected) {
    const auto path = session.expected->file;
    session.expected = parse_expectations(read_file(path, "expectations file"), path, session.duration);
  }
  return session;
}

nlohmann::ordered_json session_to_json(const Session& s) {
  using json = nlohmann::ordered_json;
  auto relative = [&](const std::filesystem::path& p) {
    auto rel = p.lexically_relative(s.dir);
    return (rel.empty() || rel.string().starts_with("..")) ? p.string() : rel.string();
  };
  json cams = json::array();
  for (const auto& c : s.cameras) {
    json areas = json::object();
    for (const auto& a : c.areas) areas[a.name] = {a.rect.x, a.rect.y, a.rect.width, a.rect.height};
    json cam = {{"id", c.id}, {"file", relative(c.file)}, {"fps", c.fps}, {"width", c.width}, {"height", c.height},
                {"start_offset_s", to_seconds(c.start_offset)}, {"areas", areas}};
    if (!c.timestamps_file.empty()) cam["timestamps"] = relative(c.timestamps_file);
    cams.push_back(cam);
  }
  json mics = json::array();
  for (const auto& m : s.microphones)
    mics.push_back({{"id", m.id}, {"file", relative(m.file)}, {"sample_rate", m.sample_rate}, {"area", m.area},
                    {"start_offset_s", to_seconds(m.start_offset)}});
  json j = {{"format", kSessionFormat}, {"version", kSessionVersion}, {"name", s.name},
            {"description", s.description}, {"start_time", format_iso8601(s.start)},
            {"duration_s", to_seconds(s.duration)}, {"cameras", cams}, {"microphones", mics}};
  if (s.expected) j["expected"] = relative(s.expected->file);
  return j;
}

}  // namespace dubravka
