#include "dubravka/realizer/behaviour_model.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <map>

#include "dubravka/realizer/sync_ref.hpp"

namespace dubravka::realizer {
namespace {

using namespace std::string_view_literals;
constexpr std::array kSevenPoints = {"start"sv, "ready"sv, "strokeStart"sv, "stroke"sv, "strokeEnd"sv, "relax"sv, "end"sv};
constexpr std::array kStartEnd = {"start"sv, "end"sv};
constexpr std::array kReadyRelax = {"start"sv, "ready"sv, "relax"sv, "end"sv};
constexpr std::array kFace = {"start"sv, "attackPeak"sv, "relax"sv, "end"sv};
constexpr std::array kStartOnly = {"start"sv};

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// Phase times of one execution of a gesture (ready, strokeStart, stroke, strokeEnd, relax, end), s.
struct GesturePhases {
  double ready, stroke_start, stroke, stroke_end, relax, end;
};
GesturePhases gesture_phases(const std::string& lexeme, bool pointing) {
  static const std::map<std::string, GesturePhases> lexicon = {
      {"BEAT", {0.25, 0.30, 0.40, 0.55, 0.75, 1.00}},
      {"WAVE", {0.40, 0.50, 0.90, 1.40, 1.70, 2.10}},
      {"DEICTIC", {0.40, 0.50, 0.65, 1.00, 1.30, 1.70}},
      {"POINT", {0.40, 0.50, 0.65, 1.00, 1.30, 1.70}},
      {"CUP", {0.35, 0.45, 0.60, 0.90, 1.20, 1.50}},
  };
  auto it = lexicon.find(pointing ? "POINT" : upper(lexeme));
  if (it != lexicon.end()) return it->second;
  return {0.35, 0.45, 0.60, 0.90, 1.20, 1.50};  // an average gesture
}

int repetitions(const BehaviourSpec& spec) {
  double r = spec.number("repetition", 1);
  return static_cast<int>(std::clamp(std::round(r), 1.0, 1000.0));
}

void add_points(BehaviourModel& m, std::initializer_list<std::pair<std::string_view, double>> points) {
  for (auto& [name, offset] : points) m.points.push_back({std::string(name), offset, true});
}

// Strokes 2..N of a repeated behaviour: helper points for "stroke:N" references.
void add_stroke_indices(BehaviourModel& m, double first_stroke, double period, int count) {
  for (int i = 1; i <= count; ++i)
    m.points.push_back({"stroke:" + std::to_string(i), first_stroke + (i - 1) * period, false});
}

void gesture_model(BehaviourModel& m, const BehaviourSpec& spec, const ModelDefaults& d) {
  bool pointing = spec.type == BehaviourType::Pointing;
  GesturePhases p = gesture_phases(spec.attribute("lexeme"), pointing);
  if (d.gesture_phases)
    if (auto lexicon = d.gesture_phases(spec)) p = {(*lexicon)[0], (*lexicon)[1], (*lexicon)[2], (*lexicon)[3], (*lexicon)[4], (*lexicon)[5]};
  int r = repetitions(spec);
  double period = p.stroke_end - p.stroke_start;
  double extra = period * (r - 1);
  add_points(m, {{"start", 0}, {"ready", p.ready}, {"strokeStart", p.stroke_start}, {"stroke", p.stroke},
                 {"strokeEnd", p.stroke_end + extra}, {"relax", p.relax + extra}, {"end", p.end + extra}});
  add_stroke_indices(m, p.stroke, period, r);
  std::string mode = upper(spec.attribute("mode", "RIGHT_HAND"));
  if (mode == "LEFT_HAND") m.body_parts = {"left_arm"};
  else if (mode == "BOTH_HANDS") m.body_parts = {"left_arm", "right_arm"};
  else m.body_parts = {"right_arm"};
}

void head_model(BehaviourModel& m, const BehaviourSpec& spec, const ModelDefaults& d) {
  std::string lexeme = upper(spec.attribute("lexeme", "NOD"));
  double base = lexeme == "SHAKE" ? d.head_shake : lexeme == "TILT" ? d.head_tilt : d.head_nod;
  int r = repetitions(spec);
  double period = d.repetition_growth * base;  // thesis: +75% of one nod per extra repetition
  double extra = period * (r - 1);
  add_points(m, {{"start", 0}, {"ready", 0.15 * base}, {"strokeStart", 0.2 * base}, {"stroke", 0.35 * base},
                 {"strokeEnd", 0.6 * base + extra}, {"relax", 0.8 * base + extra}, {"end", base + extra}});
  add_stroke_indices(m, 0.35 * base, period, r);
  m.body_parts = {"head"};
}

// Time to turn the gaze through `amplitude` degrees with the given body parts.
double gaze_movement(const BehaviourSpec& spec, const ModelDefaults& d, std::vector<std::string>& parts) {
  double amplitude = std::abs(d.gaze_default_amplitude + spec.number("offsetAngle", 0));
  std::string influence = upper(spec.attribute("influence", "EYES"));
  parts = {"eyes"};
  if (influence == "EYES") return 0.021 + 0.0022 * amplitude;  // saccade main sequence
  parts.push_back("head");
  if (influence == "NECK" || influence == "HEAD") return 0.15 + amplitude / 120.0;
  parts.push_back("torso");
  return 0.30 + amplitude / 90.0;
}

// RealActor au_duration: "attack;sustain;decay" in milliseconds, or one overall duration.
void face_phases(const BehaviourSpec& spec, const ModelDefaults& d, double& a, double& s, double& r) {
  a = d.face_attack, s = d.face_sustain, r = d.face_decay;
  std::string text = spec.attribute("au_duration");
  if (text.empty()) return;
  std::vector<double> values;
  std::size_t from = 0;
  while (from <= text.size()) {
    std::size_t semi = text.find(';', from);
    auto v = parse_number(std::string_view(text).substr(from, semi == std::string::npos ? std::string::npos : semi - from));
    if (!v || *v < 0) return;  // unusable: keep the defaults
    values.push_back(*v / 1000.0);
    if (semi == std::string::npos) break;
    from = semi + 1;
  }
  if (values.size() == 3) {
    a = values[0], s = values[1], r = values[2];
  } else if (values.size() == 1) {
    double scale = values[0] / (a + s + r);
    a *= scale, s *= scale, r *= scale;
  }
}

double locomotion_duration(const BehaviourSpec& spec, const ModelDefaults& d) {
  std::string target = spec.attribute("target");
  std::vector<double> xyz;
  std::size_t from = 0;
  while (from <= target.size() && !target.empty()) {
    std::size_t sep = target.find_first_of("; ,", from);
    if (auto v = parse_number(std::string_view(target).substr(from, sep == std::string::npos ? std::string::npos : sep - from)))
      xyz.push_back(*v);
    if (sep == std::string::npos) break;
    from = sep + 1;
  }
  double distance = d.locomotion_default_distance;
  if (xyz.size() == 3) distance = std::sqrt(xyz[0] * xyz[0] + xyz[1] * xyz[1] + xyz[2] * xyz[2]);
  double speed = upper(spec.attribute("manner", "WALK")) == "RUN" ? d.run_speed : d.walk_speed;
  return std::min(distance / speed + 0.5, 3600.0);  // +0.5 s to speed up and slow down
}

void speech_model(BehaviourModel& m, const BehaviourSpec& spec, const SpeechTiming& speech) {
  SpeechTimes times = speech.time(spec.words, spec.audio_file);
  m.rigid = true;
  m.body_parts = {"voice"};
  m.points.push_back({"start", 0, true});
  double last = 0;
  for (const SpeechMark& mark : spec.marks) {
    double t = mark.word_index < times.word_starts.size() ? times.word_starts[mark.word_index] : times.duration;
    if (mark.time) t = *mark.time;  // measured in the recording: trust it
    t = std::max(t, last);          // keep the canonical order monotone
    last = t;
    m.points.push_back({mark.id, t, true});
  }
  m.points.push_back({"end", std::max(times.duration, last), true});
}

}  // namespace

int BehaviourModel::find(std::string_view name) const {
  for (std::size_t i = 0; i < points.size(); ++i)
    if (points[i].name == name) return static_cast<int>(i);
  return -1;
}

std::span<const std::string_view> default_sync_points(BehaviourType type) {
  switch (type) {
    case BehaviourType::Gesture:
    case BehaviourType::Pointing:
    case BehaviourType::Head: return kSevenPoints;
    case BehaviourType::Gaze:
    case BehaviourType::Posture:
    case BehaviourType::Locomotion: return kReadyRelax;
    case BehaviourType::Face:
    case BehaviourType::FaceLexeme:
    case BehaviourType::FaceFacs: return kFace;
    case BehaviourType::Emit: return kStartOnly;
    default: return kStartEnd;
  }
}

bool is_sync_point_name(BehaviourType type, std::string_view name) {
  auto points = default_sync_points(type);
  return std::find(points.begin(), points.end(), name) != points.end();
}

BehaviourModel build_model(const BehaviourSpec& spec, const SpeechTiming& speech, const ModelDefaults& d) {
  BehaviourModel m;
  switch (spec.type) {
    case BehaviourType::Speech: speech_model(m, spec, speech); break;
    case BehaviourType::Gesture:
    case BehaviourType::Pointing: gesture_model(m, spec, d); break;
    case BehaviourType::Head: head_model(m, spec, d); break;
    case BehaviourType::HeadDirectionShift:
      add_points(m, {{"start", 0}, {"end", d.head_direction_shift}});
      m.body_parts = {"head"};
      break;
    case BehaviourType::Gaze: {
      double move = gaze_movement(spec, d, m.body_parts);
      add_points(m, {{"start", 0}, {"ready", move}, {"relax", move + d.gaze_hold}, {"end", 2 * move + d.gaze_hold}});
      break;
    }
    case BehaviourType::GazeShift:
      add_points(m, {{"start", 0}, {"end", gaze_movement(spec, d, m.body_parts)}});
      break;
    case BehaviourType::Face:
    case BehaviourType::FaceLexeme:
    case BehaviourType::FaceFacs: {
      double a, s, r;
      face_phases(spec, d, a, s, r);
      add_points(m, {{"start", 0}, {"attackPeak", a}, {"relax", a + s}, {"end", a + s + r}});
      // Different action units blend; the same one cannot do two things at once.
      m.body_parts = {"face:" + (spec.type == BehaviourType::FaceFacs ? "au" + spec.attribute("au")
                                                                       : upper(spec.attribute("lexeme")))};
      break;
    }
    case BehaviourType::FaceShift:
      add_points(m, {{"start", 0}, {"end", d.face_attack}});
      m.body_parts = {"face:" + upper(spec.attribute("lexeme"))};
      break;
    case BehaviourType::Posture:
      add_points(m, {{"start", 0}, {"ready", d.posture_transition}, {"relax", d.posture_transition + d.posture_hold},
                     {"end", 2 * d.posture_transition + d.posture_hold}});
      m.body_parts = {"torso", "legs"};
      break;
    case BehaviourType::PostureShift:
      add_points(m, {{"start", 0}, {"end", d.posture_transition}});
      m.body_parts = {"torso", "legs"};
      break;
    case BehaviourType::Locomotion: {
      double total = locomotion_duration(spec, d);
      add_points(m, {{"start", 0}, {"ready", 0.25}, {"relax", total - 0.25}, {"end", total}});
      m.body_parts = {"legs"};
      break;
    }
    case BehaviourType::Wait:
      add_points(m, {{"start", 0}, {"end", std::clamp(spec.number("max-wait", 0), 0.0, 3600.0)}});
      break;
    case BehaviourType::Emit: add_points(m, {{"start", 0}}); break;
    case BehaviourType::Interrupt:
    case BehaviourType::Activate: add_points(m, {{"start", 0}, {"end", 0}}); break;
  }
  return m;
}

}  // namespace dubravka::realizer
