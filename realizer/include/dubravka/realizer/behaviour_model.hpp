#pragma once
// Duration models: for each behaviour, its sync points with default times from its start, and the
// body parts it occupies. The planner stretches these between the points that references fix.
#include <array>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "dubravka/realizer/bml_document.hpp"
#include "dubravka/realizer/speech_timing.hpp"

namespace dubravka::realizer {

struct SyncPointModel {
  std::string name;
  double offset = 0;     // seconds after the behaviour's start, nondecreasing along the list
  bool reported = true;  // false for helper points such as "stroke:2" (no syncPointProgress)
};

struct BehaviourModel {
  std::vector<SyncPointModel> points;  // canonical order: BML default order, speech marks in text order
  bool rigid = false;                  // speech: cannot be stretched, only moved
  std::vector<std::string> body_parts;

  int find(std::string_view name) const;  // index or -1
};

// The BML 1.0 default sync points of a behaviour type, in order.
std::span<const std::string_view> default_sync_points(BehaviourType type);
bool is_sync_point_name(BehaviourType type, std::string_view name);

// Natural phase times of a gesture (ready, strokeStart, stroke, strokeEnd, relax, end; seconds from its
// start) from a gesture lexicon, for one execution; nullopt when the lexicon does not know it. The motion
// module provides one from assets/gestures (motion::lexicon_phases); without it a small built-in table
// is used.
using GesturePhaseLookup = std::function<std::optional<std::array<double, 6>>(const BehaviourSpec& spec)>;

// Tunable defaults (seconds). RealActor's: face attack/sustain/decay 0.4/1.2/0.35, a head nod's
// time grows by 75% for every extra repetition.
struct ModelDefaults {
  double head_nod = 0.6, head_shake = 0.8, head_tilt = 1.0;
  double repetition_growth = 0.75;
  double face_attack = 0.4, face_sustain = 1.2, face_decay = 0.35;
  double gaze_hold = 1.0;                 // gaze: between ready and relax
  double gaze_default_amplitude = 20.0;   // degrees, when the target's direction is unknown
  double walk_speed = 1.2, run_speed = 3.0;  // m/s
  double locomotion_default_distance = 2.0;  // metres, when the target is not a position
  double posture_transition = 1.0, posture_hold = 2.0;
  double head_direction_shift = 0.5;
  GesturePhaseLookup gesture_phases;  // empty: the built-in table
};

BehaviourModel build_model(const BehaviourSpec& spec, const SpeechTiming& speech, const ModelDefaults& defaults = {});

}  // namespace dubravka::realizer
