#include "session_scenario.hpp"

#include <fstream>
#include <set>
#include <sstream>

#include "dubravka/core/json_locate.hpp"
#include "dubravka/core/paths.hpp"

namespace dubravka::kiosk::scenario {
namespace {

using json = nlohmann::json;

// Reads fields and collects problems, each with the line of the value it concerns.
class Reader {
 public:
  Reader(std::string_view text, std::filesystem::path file) : text_(text), file_(std::move(file)) {}

  int line_of(const std::vector<JsonStep>& at) const {
    auto off = locate_json_value(text_, at);
    return off ? line_column_at(text_, *off).first : 0;
  }
  void error(const std::vector<JsonStep>& at, const std::string& reason) {
    errors.push_back({file_, line_of(at), 0, path_string(at) + ": " + reason});
  }
  static std::vector<JsonStep> key(std::vector<JsonStep> at, const std::string& k) {
    at.push_back({k, 0, false});
    return at;
  }
  static std::vector<JsonStep> index(std::vector<JsonStep> at, std::size_t i) {
    at.push_back({"", i, true});
    return at;
  }
  static std::string path_string(const std::vector<JsonStep>& at) {
    std::string s;
    for (const auto& step : at) s += step.is_index ? "[" + std::to_string(step.index) + "]" : (s.empty() ? "" : ".") + step.key;
    return s.empty() ? "(top)" : s;
  }

  template <class T>
  void get(const json& obj, const std::vector<JsonStep>& at, const char* k, T& out, bool required = false) {
    auto it = obj.find(k);
    if (it == obj.end()) {
      if (required) error(at, std::string("missing field '") + k + "'");
      return;
    }
    try {
      if constexpr (std::is_same_v<T, std::string>) {
        if (!it->is_string()) throw std::invalid_argument("a string");
      } else if constexpr (std::is_same_v<T, bool>) {
        if (!it->is_boolean()) throw std::invalid_argument("true or false");
      } else {
        if (!it->is_number()) throw std::invalid_argument("a number");
      }
      out = it->get<T>();
    } catch (const std::exception& e) {
      error(key(at, k), std::string("must be ") + e.what());
    }
  }
  void range(const std::vector<JsonStep>& at, double v, double lo, double hi) {
    if (!(v >= lo && v <= hi)) {
      std::ostringstream s;
      s << v << " is outside [" << lo << ", " << hi << "]";
      error(at, s.str());
    }
  }

  std::vector<Diagnostic> errors;

 private:
  std::string_view text_;
  std::filesystem::path file_;
};

const std::set<std::string> kAreas = {"left", "right"};

// f(element, where it is) for each element of the array `name` in j; nothing when it is absent.
template <class F>
void each_of(const json& j, const std::vector<JsonStep>& at, const char* name, F&& f) {
  const auto a = j.find(name);
  if (a == j.end() || !a->is_array()) return;
  for (std::size_t i = 0; i < a->size(); ++i) f((*a)[i], Reader::index(Reader::key(at, name), i));
}

void parse_camera(Reader& r, const json& j, const std::vector<JsonStep>& at, const Scenario& s, Camera& c) {
  r.get(j, at, "id", c.id, true);
  std::string bg;
  r.get(j, at, "background", bg, true);
  c.background = bg;
  if (!bg.empty() && !std::filesystem::exists(c.background))
    r.error(Reader::key(at, "background"), "no such image: " + bg);
  if (auto p = j.find("position"); p != j.end()) {
    if (!p->is_array() || p->size() != 3 || !(*p)[0].is_number() || !(*p)[1].is_number() || !(*p)[2].is_number())
      r.error(Reader::key(at, "position"), "must be [x, y, z] in metres");
    else
      c.position = {(*p)[0].get<float>(), (*p)[1].get<float>(), (*p)[2].get<float>()};
  }
  r.get(j, at, "yaw_deg", c.yaw_deg);
  auto areas = j.find("areas");
  if (areas == j.end() || !areas->is_object() || areas->empty()) {
    r.error(at, "needs 'areas': {\"left\": [x, y, w, h], ...}");
    return;
  }
  for (auto& [name, rect] : areas->items()) {
    const auto where = Reader::key(Reader::key(at, "areas"), name);
    if (!kAreas.count(name)) r.error(where, "area '" + name + "': must be left or right");
    if (!rect.is_array() || rect.size() != 4) {
      r.error(where, "must be [x, y, width, height]");
      continue;
    }
    Rect box;
    int* v[] = {&box.x, &box.y, &box.width, &box.height};
    bool ok = true;
    for (int k = 0; k < 4; ++k) {
      if (!rect[k].is_number_integer()) ok = false;
      else *v[k] = rect[k].get<int>();
    }
    if (!ok || box.x < 0 || box.y < 0 || box.width <= 0 || box.height <= 0 || box.x + box.width > s.width ||
        box.y + box.height > s.height) {
      r.error(where, "must be whole pixels inside the " + std::to_string(s.width) + "x" + std::to_string(s.height) + " frame");
      continue;
    }
    c.areas.push_back({name, box});
  }
}

void parse_line(Reader& r, const json& j, const std::vector<JsonStep>& at, Line& l) {
  l.line = r.line_of(at);
  r.get(j, at, "at_s", l.at, true);
  r.get(j, at, "text", l.text);
  std::string rec;
  r.get(j, at, "recording", rec);
  if (!rec.empty()) {
    l.recording = shared_assets_dir() / "speech" / rec;
    if (!std::filesystem::exists(l.recording))
      r.error(Reader::key(at, "recording"), "no shared recording " + l.recording.string());
  } else if (l.text.empty()) {
    r.error(at, "a line needs 'text' (spoken by espeak-ng) or 'recording' (a file under shared/assets/speech)");
  }
  r.get(j, at, "voice", l.voice);
  r.get(j, at, "rate", l.rate);
  r.get(j, at, "pitch", l.pitch);
  r.get(j, at, "gain_db", l.gain_db);
  r.range(Reader::key(at, "rate"), l.rate, 80, 450);
  r.range(Reader::key(at, "pitch"), l.pitch, 0, 99);
  r.range(Reader::key(at, "gain_db"), l.gain_db, -40, 12);
}

void parse_visitor(Reader& r, const json& j, const std::vector<JsonStep>& at, Scenario& s, Visitor& v) {
  v.line = r.line_of(at);
  r.get(j, at, "id", v.id, true);
  std::string character, role = "user";
  r.get(j, at, "character", character, true);
  v.character = shared_assets_dir() / "characters" / "visitors" / character;
  if (!character.empty() && !std::filesystem::exists(v.character))
    r.error(Reader::key(at, "character"), "no shared visitor character " + v.character.string());
  r.get(j, at, "role", role);
  if (role == "user") v.role = Role::User;
  else if (role == "observer") v.role = Role::Observer;
  else if (role == "passer") v.role = Role::Passer;
  else r.error(Reader::key(at, "role"), "'" + role + "': must be user, observer or passer");
  r.get(j, at, "area", v.area, v.role != Role::Passer);
  if (!v.area.empty() && !kAreas.count(v.area)) r.error(Reader::key(at, "area"), "must be left or right");
  r.get(j, at, "from_side", v.from_side);
  if (v.from_side.empty()) v.from_side = v.area.empty() ? "left" : v.area;
  if (!kAreas.count(v.from_side)) r.error(Reader::key(at, "from_side"), "must be left or right");
  r.get(j, at, "enter_s", v.enter, true);
  r.get(j, at, "leave_s", v.leave);
  r.get(j, at, "join_s", v.join);
  if (v.leave <= v.enter) r.error(Reader::key(at, "leave_s"), "must come after enter_s");
  if (v.role == Role::Observer && v.join >= 0 && (v.join <= v.enter || v.join >= v.leave))
    r.error(Reader::key(at, "join_s"), "must lie between enter_s and leave_s");
  each_of(j, at, "turns", [&](const json& item, const std::vector<JsonStep>& t_at) {
    Turn t;
    r.get(item, t_at, "from_s", t.from, true);
    r.get(item, t_at, "to_s", t.to, true);
    r.get(item, t_at, "toward", t.toward, true);
    if (t.toward != "other" && t.toward != "away" && t.toward != "down") r.error(Reader::key(t_at, "toward"), "must be other, away or down");
    if (t.to <= t.from) r.error(Reader::key(t_at, "to_s"), "must come after from_s");
    v.turns.push_back(t);
  });
  each_of(j, at, "lines", [&](const json& item, const std::vector<JsonStep>& l_at) {
    Line l;
    parse_line(r, item, l_at, l);
    v.lines.push_back(l);
  });
  (void)s;
}

void parse_sound(Reader& r, const json& j, const std::vector<JsonStep>& at, Sound& snd) {
  r.get(j, at, "kind", snd.kind, true);
  static const std::set<std::string> kinds = {"cough", "door", "music", "tone"};
  if (!snd.kind.empty() && !kinds.count(snd.kind)) r.error(Reader::key(at, "kind"), "'" + snd.kind + "': must be cough, door, music or tone");
  r.get(j, at, "at_s", snd.at, true);
  snd.duration = snd.kind == "music" ? 6 : snd.kind == "tone" ? 0.5 : snd.kind == "door" ? 1.2 : 0.6;
  r.get(j, at, "duration_s", snd.duration);
  r.get(j, at, "near", snd.near);
  if (snd.near.empty()) snd.near = "door";
  if (snd.near != "left" && snd.near != "right" && snd.near != "door") r.error(Reader::key(at, "near"), "must be left, right or door");
  r.get(j, at, "level_db", snd.level_db);
  r.get(j, at, "frequency_hz", snd.frequency);
  r.range(Reader::key(at, "duration_s"), snd.duration, 0.05, 60);
  r.range(Reader::key(at, "level_db"), snd.level_db, -60, 0);
}

}  // namespace

glm::vec2 stand_point(const std::string& area) { return {area == "left" ? -0.5f : 0.5f, -1.5f}; }

Scenario parse(std::string_view text, const std::filesystem::path& file) {
  Scenario s;
  s.file = file;
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    auto [line, column] = line_column_at(text, e.byte > 0 ? e.byte - 1 : 0);
    throw InputError(Diagnostic{file, line, column, std::string("not JSON: ") + e.what()});
  }
  Reader r(text, file);
  if (!j.is_object()) throw InputError(Diagnostic{file, 1, 1, "a scenario is a JSON object"});
  const std::vector<JsonStep> top;
  std::string format;
  r.get(j, top, "format", format, true);
  if (!format.empty() && format != "dubravka-scenario") r.error(Reader::key(top, "format"), "must be \"dubravka-scenario\"");
  r.get(j, top, "name", s.name);
  if (s.name.empty()) s.name = file.parent_path().filename().string();
  r.get(j, top, "description", s.description);
  r.get(j, top, "start_time", s.start_time);
  r.get(j, top, "duration_s", s.duration, true);
  r.get(j, top, "fps", s.fps);
  r.get(j, top, "width", s.width);
  r.get(j, top, "height", s.height);
  r.get(j, top, "seed", s.seed);
  r.get(j, top, "heldout", s.heldout);
  r.get(j, top, "room_noise_db", s.room_noise_db);
  r.get(j, top, "sensor_noise", s.sensor_noise);
  r.range(Reader::key(top, "duration_s"), s.duration, 1, 900);
  r.range(Reader::key(top, "fps"), s.fps, 1, 60);
  r.range(Reader::key(top, "width"), s.width, 64, 1920);
  r.range(Reader::key(top, "height"), s.height, 48, 1080);
  r.range(Reader::key(top, "room_noise_db"), s.room_noise_db, -90, -20);
  if (!parse_iso8601(s.start_time)) r.error(Reader::key(top, "start_time"), "not an ISO 8601 UTC time");
  if (auto cams = j.find("cameras"); cams != j.end() && cams->is_array() && !cams->empty() && cams->size() <= 2) {
    for (std::size_t i = 0; i < cams->size(); ++i) {
      Camera c;
      parse_camera(r, (*cams)[i], Reader::index(Reader::key(top, "cameras"), i), s, c);
      s.cameras.push_back(c);
    }
  } else {
    r.error(top, "needs 'cameras': one or two");
  }
  std::set<std::string> ids;
  each_of(j, top, "visitors", [&](const json& item, const std::vector<JsonStep>& at) {
    Visitor v;
    parse_visitor(r, item, at, s, v);
    if (!ids.insert(v.id).second) r.error(Reader::key(at, "id"), "visitor '" + v.id + "' is named twice");
    s.visitors.push_back(v);
  });
  each_of(j, top, "sounds", [&](const json& item, const std::vector<JsonStep>& at) {
    Sound snd;
    parse_sound(r, item, at, snd);
    s.sounds.push_back(snd);
  });
  if (auto acts = j.find("actions"); acts != j.end() && acts->is_array()) {
    s.actions = *acts;
    for (std::size_t i = 0; i < acts->size(); ++i) {
      const auto at = Reader::index(Reader::key(top, "actions"), i);
      s.action_lines.push_back(r.line_of(at));
      if (!(*acts)[i].is_object() || !(*acts)[i].contains("what")) r.error(at, "an action is an object with 'what'");
    }
  }
  if (!r.errors.empty()) throw InputError(r.errors);
  return s;
}

Scenario load(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(Diagnostic{file, 0, 0, "cannot read the scenario"});
  std::ostringstream text;
  text << in.rdbuf();
  return parse(text.str(), file);
}

}  // namespace dubravka::kiosk::scenario
