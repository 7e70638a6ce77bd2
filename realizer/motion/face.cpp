#include "dubravka/realizer/motion/face.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <string>

namespace dubravka::realizer::motion {
namespace {

using AuList = std::vector<std::pair<int, float>>;

const std::map<std::string, AuList>& expressions() {
  static const std::map<std::string, AuList> table = {
      // Table 3 (thesis) where it was recognised well.
      {"JOY", {{6, 0.8f}, {12, 1.0f}, {25, 0.3f}}},
      {"SURPRISE", {{1, 1.0f}, {2, 1.0f}, {5, 0.8f}, {26, 0.8f}}},
      {"SADNESS", {{1, 1.0f}, {4, 0.6f}, {11, 0.4f}, {15, 1.0f}, {17, 0.3f}}},
      {"SADNESS2", {{6, 0.5f}, {15, 1.0f}}},
      // Improved prototypes (see face.hpp).
      {"ANGER", {{4, 1.0f}, {5, 0.6f}, {7, 0.9f}, {23, 0.8f}, {24, 0.6f}, {9, 0.2f}}},
      {"FEAR", {{1, 1.0f}, {2, 0.7f}, {4, 0.6f}, {5, 1.0f}, {7, 0.3f}, {20, 0.9f}, {26, 0.6f}}},
      {"DISGUST", {{9, 1.0f}, {10, 0.9f}, {15, 0.5f}, {17, 0.6f}, {4, 0.3f}}},
      {"CONTEMPT", {{14, 0.8f}, {12, 0.3f}}},
      {"WINK", {{46, 1.0f}, {12, 0.3f}}},
      // BML 1.0 faceLexeme vocabulary.
      {"OBLIQUE_BROWS", {{1, 1.0f}, {4, 0.4f}}},
      {"RAISE_BROWS", {{1, 1.0f}, {2, 1.0f}}},
      {"RAISE_LEFT_BROW", {{2, 1.0f}}},
      {"RAISE_RIGHT_BROW", {{2, 1.0f}}},
      {"LOWER_BROWS", {{4, 1.0f}}},
      {"LOWER_LEFT_BROW", {{4, 0.7f}}},
      {"LOWER_RIGHT_BROW", {{4, 0.7f}}},
      {"LOWER_MOUTH_CORNERS", {{15, 1.0f}}},
      {"LOWER_LEFT_MOUTH_CORNER", {{15, 0.6f}}},
      {"LOWER_RIGHT_MOUTH_CORNER", {{15, 0.6f}}},
      {"RAISE_MOUTH_CORNERS", {{12, 1.0f}}},
      {"RAISE_LEFT_MOUTH_CORNER", {{12, 0.6f}}},
      {"RAISE_RIGHT_MOUTH_CORNER", {{12, 0.6f}}},
      {"OPEN_MOUTH", {{26, 1.0f}, {25, 0.5f}}},
      {"OPEN_LIPS", {{25, 1.0f}}},
      {"WIDEN_EYES", {{5, 1.0f}}},
      {"CLOSE_EYES", {{43, 1.0f}}},
      {"SMILE", {{12, 1.0f}, {6, 0.4f}}},
      {"FROWN", {{4, 1.0f}, {15, 0.3f}}},
  };
  return table;
}

std::string canonical(std::string lexeme) {
  static const std::map<std::string, std::string> aliases = {
      {"HAPPY", "JOY"}, {"HAPPINESS", "JOY"}, {"SMILING", "SMILE"}, {"SAD", "SADNESS"}, {"ANGRY", "ANGER"},
      {"MAD", "ANGER"}, {"AFRAID", "FEAR"}, {"SCARED", "FEAR"}, {"FEARFUL", "FEAR"}, {"SURPRISED", "SURPRISE"},
      {"DISGUSTED", "DISGUST"}, {"DISGUST1", "DISGUST"}, {"DISGUST2", "DISGUST"}, {"SADNESS1", "SADNESS"},
      {"SAD2", "SADNESS2"}, {"CONTEMPTUOUS", "CONTEMPT"}};
  auto it = aliases.find(lexeme);
  return it == aliases.end() ? lexeme : it->second;
}

// Thesis 4.2.1's attack shape, normalised: linear to 2/3 over the first half, then easing into the peak.
float attack_curve(float x) {
  x = clamp01(x);
  return x < 0.5f ? (4.0f / 3.0f) * x : 1.0f - (4.0f / 3.0f) * (1 - x) * (1 - x);
}

int au_number(std::string_view text) {
  std::string s = upper(text);
  if (s.rfind("AU", 0) == 0) s = s.substr(2);
  if (s.empty() || s.size() > 3 || !std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; })) return 0;
  return std::atoi(s.c_str());
}

}  // namespace

void ChannelSink::set(std::size_t channel, float weight) {
  if (channel >= kChannelCount || !std::isfinite(weight)) return;
  float w = std::clamp(weight, 0.0f, 1.0f);
  channels_[channel] = 1.0f - (1.0f - channels_[channel]) * (1.0f - w);
}

void ChannelSink::set(std::string_view channel, float weight) {
  if (auto c = channel_by_name(channel)) set(*c, weight);
}

std::vector<std::pair<int, float>> expression_aus(std::string_view lexeme) {
  auto it = expressions().find(canonical(upper(lexeme)));
  return it == expressions().end() ? AuList{} : it->second;
}

void FaceController::blink(double start, double duration, float amount) {
  double d = std::max(duration, 0.06);
  instances_.push_back({au_channel(45), std::clamp(amount, 0.0f, 1.0f), start, start + 0.35 * d, start + 0.45 * d, start + d, 0, 0, false, -1});
}

void FaceController::add_behaviour(double t, const Behaviour& b) {
  (void)t;
  float amount = static_cast<float>(b.number("amount", defaults_.amount));
  if (amount > 1.0f) amount = std::min(amount / 2.0f, 1.0f);  // RealActor namespace intensity 1..2
  double start = b.start();
  double peak = b.sync("attackPeak", start + defaults_.attack);
  double relax = b.sync("relax", peak + defaults_.sustain);
  double end = b.sync("end", relax + defaults_.decay);
  AuList aus;
  if (b.type == BehaviourType::FaceFacs) {
    int au = au_number(b.attr("au"));
    if (au >= 1 && au <= static_cast<int>(kAuCount)) aus.push_back({au, 1.0f});
  } else {
    std::string lexeme = b.upper_attr("lexeme");
    std::string side = b.upper_attr("side", "BOTH");
    if (lexeme == "EYEBROW" || lexeme == "EYEBROWS") {  // RealActor <face type="eyebrow">: raise or lower
      std::string part = b.upper_attr("eyebrow_part", "BOTH");
      if (amount >= 0) {
        if (part != "OUTER") aus.push_back({1, 1.0f});
        if (part != "INNER") aus.push_back({2, 1.0f});
      } else {
        aus.push_back({4, 1.0f});
      }
    } else if (lexeme == "MOUTH") {
      std::string dir = b.upper_attr("direction", "Y");
      if (dir == "X") aus.push_back({amount >= 0 ? 20 : 18, 1.0f});
      else aus.push_back({amount >= 0 ? 12 : 15, 1.0f});
    } else if (lexeme == "BLINK") {
      blink(start, std::clamp(end - start, 0.1, 0.4), 1.0f);
      return;
    } else {
      aus = expression_aus(lexeme);
    }
    amount = std::abs(amount);
  }
  if (b.type == BehaviourType::FaceShift) {  // the new neutral face, kept after the behaviour ends
    baseline_from_ = baseline_to_;
    double now = std::min(t, start);
    for (std::size_t c = 0; c < kChannelCount; ++c) {
      float p = progress(now, baseline_start_, baseline_end_);
      baseline_from_[c] = baseline_from_[c] + (baseline_to_[c] - baseline_from_[c]) * p;
    }
    baseline_to_.fill(0);
    for (auto& [au, w] : aus) baseline_to_[au_channel(au)] = std::clamp(w * amount, 0.0f, 1.0f);
    baseline_start_ = start;
    baseline_end_ = b.end();
    return;
  }
  for (auto& [au, w] : aus)
    instances_.push_back({au_channel(au), std::clamp(w * amount, 0.0f, 1.0f), start, peak, relax, end, b.serial, 0, false, -1});
}

float FaceController::envelope(const Instance& in, double t) const {
  if (t < in.start || t >= in.end) return 0;
  if (t < in.peak) return in.from + (in.intensity - in.from) * attack_curve(progress(t, in.start, in.peak));
  if (t < in.relax) return in.intensity;
  return in.intensity * (1.0f - progress(t, in.relax, in.end));  // linear fall (thesis)
}

void FaceController::evaluate(double t, std::vector<Behaviour*>& live, std::array<float, kChannelCount>& channels) {
  for (Behaviour* b : live) {
    bool face = b->type == BehaviourType::Face || b->type == BehaviourType::FaceLexeme ||
                b->type == BehaviourType::FaceFacs || b->type == BehaviourType::FaceShift;
    if (face && !b->begun) {
      b->begun = true;
      add_behaviour(t, *b);
    }
  }
  // Drop what is over or whose behaviour vanished; follow interruptions.
  std::erase_if(instances_, [&](Instance& in) {
    if (t >= in.end) return true;
    if (in.owner == 0) return false;
    for (const Behaviour* b : live)
      if (b->serial == in.owner) {
        in.cut = b->cut;
        return false;
      }
    return true;
  });
  float bp = progress(t, baseline_start_, baseline_end_);
  for (std::size_t c = 0; c < kChannelCount; ++c) channels[c] = baseline_from_[c] + (baseline_to_[c] - baseline_from_[c]) * bp;
  for (Instance& in : instances_) {
    if (t < in.start) continue;
    if (!in.begun) {  // a repeated AU continues from where the face is now
      in.begun = true;
      in.from = std::min(last_[in.channel], in.intensity);
    }
    float v = envelope(in, t);
    if (in.cut >= 0) {
      float w = t <= in.cut ? 1.0f : 1.0f - smoothstep01(static_cast<float>((t - in.cut) / kInterruptFade));
      v *= w;
    }
    channels[in.channel] = std::max(channels[in.channel], v);
  }
  if (source_) {
    ChannelSink sink(channels);
    source_(t, sink);
  }
  last_ = channels;
}

}  // namespace dubravka::realizer::motion
