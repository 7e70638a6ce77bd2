#pragma once
// The face: an AU manager after thesis 4.2. Every action unit instance has attack / sustain / decay
// phases (RealActor defaults 0.4 / 1.2 / 0.35 s or au_duration, timed by the planner as start,
// attackPeak, relax, end) and an intensity (FACS A-E, or amount 0..1). An instance's attack starts from
// the channel's current value, and overlapping instances of one AU blend by their maximum, so an AU that
// repeats while the first is decaying rises again smoothly instead of dropping to neutral. Different AUs
// that drive the same morph target saturate in the rig (1 - prod(1 - w)).
//
// faceLexeme, RealActor <face type="eyebrow|mouth|blink">, <ra:face category="expression"> and faceShift
// are AU combinations (expression_aus). External channels (lip sync visemes from the speech engine, or
// anything else keyed by channel name) are merged in every frame through a ChannelSource.
#include <array>
#include <functional>
#include <string_view>
#include <utility>
#include <vector>

#include "dubravka/realizer/motion/skeleton.hpp"
#include "dubravka/realizer/motion/timeline.hpp"

namespace dubravka::realizer::motion {

// Receives externally driven channel weights for one frame.
class ChannelSink {
 public:
  explicit ChannelSink(std::array<float, kChannelCount>& channels) : channels_(channels) {}
  void set(std::size_t channel, float weight);
  // By standard name ("viseme_aa", "AU26"); unknown names are ignored.
  void set(std::string_view channel, float weight);

 private:
  std::array<float, kChannelCount>& channels_;
};
// Called once per frame with the frame time (global seconds); e.g. lip sync writing viseme weights.
using ChannelSource = std::function<void(double t, ChannelSink& sink)>;

// The AUs (and relative strength) of a facial expression or face lexeme; empty when unknown.
// Emotions follow Table 3 of the thesis for joy, surprise and sadness; anger, fear and disgust, which its
// evaluation found poorly recognised, use the full EMFACS prototypes (anger adds lid tightening and
// pressed lips instead of an open mouth; fear adds brow lowering, lip stretch and jaw drop so it is not
// read as surprise; disgust adds the nose wrinkle and upper-lip raise).
std::vector<std::pair<int, float>> expression_aus(std::string_view lexeme);

struct FaceDefaults {
  double attack = 0.4, sustain = 1.2, decay = 0.35;  // RealActor defaults (seconds)
  float amount = 0.5f;                               // when neither amount nor intensity is given
};

class FaceController {
 public:
  explicit FaceController(FaceDefaults defaults = {}) : defaults_(defaults) {}

  // Adds every face behaviour in `live` that has not begun yet, then writes channel weights for time t.
  void evaluate(double t, std::vector<Behaviour*>& live, std::array<float, kChannelCount>& channels);
  // A blink (AU45) from another controller (gaze shifts, idle).
  void blink(double start, double duration = 0.16, float amount = 1.0f);
  void set_source(ChannelSource source) { source_ = std::move(source); }
  std::size_t instance_count() const { return instances_.size(); }

 private:
  struct Instance {
    std::size_t channel;
    float intensity;
    double start, peak, relax, end;
    std::uint64_t owner = 0;  // Behaviour::serial; 0 for blinks
    float from = 0;
    bool begun = false;
    double cut = -1;
  };
  void add_behaviour(double t, const Behaviour& b);
  float envelope(const Instance& in, double t) const;

  FaceDefaults defaults_;
  std::vector<Instance> instances_;
  std::array<float, kChannelCount> last_{};
  std::array<float, kChannelCount> baseline_from_{}, baseline_to_{};  // faceShift
  double baseline_start_ = 0, baseline_end_ = 0;
  ChannelSource source_;
};

}  // namespace dubravka::realizer::motion
