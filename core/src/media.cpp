#include "dubravka/core/media.hpp"

#include <stdexcept>

namespace dubravka {

void to_json(nlohmann::json& j, const VideoFrame& f) {
  j = {{"camera", f.camera}, {"index", f.index}, {"width", f.image.cols}, {"height", f.image.rows}};
}

void from_json(const nlohmann::json& j, VideoFrame& f) {
  j.at("camera").get_to(f.camera);
  j.at("index").get_to(f.index);
  f.image = cv::Mat();
}

void to_json(nlohmann::json& j, const AudioBlock& b) {
  j = {{"microphone", b.microphone},
       {"area", b.area},
       {"sample_rate", b.sample_rate},
       {"first_sample", b.first_sample},
       {"samples", b.samples.size()}};
}

void from_json(const nlohmann::json& j, AudioBlock& b) {
  j.at("microphone").get_to(b.microphone);
  b.area = j.value("area", "");
  j.at("sample_rate").get_to(b.sample_rate);
  j.at("first_sample").get_to(b.first_sample);
  b.samples.clear();
}

namespace {
constexpr const char* kStateNames[] = {"started", "ended", "failed", "recovered"};
}

void to_json(nlohmann::json& j, const SourceStatus& s) {
  j = {{"device", s.device}, {"state", kStateNames[static_cast<int>(s.state)]}, {"detail", s.detail}};
}

void from_json(const nlohmann::json& j, SourceStatus& s) {
  j.at("device").get_to(s.device);
  auto state = j.at("state").get<std::string>();
  bool known = false;
  for (int i = 0; i < 4; ++i) {
    if (state == kStateNames[i]) {
      s.state = static_cast<SourceStatus::State>(i);
      known = true;
    }
  }
  if (!known) throw std::invalid_argument("unknown source state '" + state + "'");
  s.detail = j.value("detail", "");
}

}  // namespace dubravka
