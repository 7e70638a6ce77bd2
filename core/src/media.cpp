#include "dubravka/core/media.hpp"

#include <cstring>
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

// RFC 4648 base64: the JPEG of a snapshot inside a JSON payload.
constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

std::string to_base64(const std::vector<std::uint8_t>& in) {
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < in.size(); i += 3) {
    const std::uint32_t n = (std::uint32_t{in[i]} << 16) | (i + 1 < in.size() ? std::uint32_t{in[i + 1]} << 8 : 0) |
                            (i + 2 < in.size() ? std::uint32_t{in[i + 2]} : 0);
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += i + 1 < in.size() ? kAlphabet[(n >> 6) & 63] : '=';
    out += i + 2 < in.size() ? kAlphabet[n & 63] : '=';
  }
  return out;
}

std::vector<std::uint8_t> from_base64(const std::string& in) {
  if (in.size() % 4 != 0) throw std::invalid_argument("jpeg: base64 length " + std::to_string(in.size()) + " is not a multiple of 4");
  std::vector<std::uint8_t> out;
  out.reserve(in.size() / 4 * 3);
  for (std::size_t i = 0; i < in.size(); i += 4) {
    std::uint32_t n = 0;
    int pad = 0;
    for (std::size_t k = 0; k < 4; ++k) {
      const char c = in[i + k];
      int v = 0;
      if (c == '=' && i + 4 == in.size() && k >= 2) {
        ++pad;
      } else if (const char* at = pad == 0 ? std::strchr(kAlphabet, c) : nullptr; at && c != '\0') {
        v = static_cast<int>(at - kAlphabet);
      } else {
        throw std::invalid_argument("jpeg: not base64 at character " + std::to_string(i + k + 1));
      }
      n = (n << 6) | static_cast<std::uint32_t>(v);
    }
    out.push_back(static_cast<std::uint8_t>(n >> 16));
    if (pad < 2) out.push_back(static_cast<std::uint8_t>(n >> 8));
    if (pad < 1) out.push_back(static_cast<std::uint8_t>(n));
  }
  return out;
}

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

void to_json(nlohmann::json& j, const CameraSnapshotRequest& r) {
  j = {{"camera", r.camera}, {"id", r.id}, {"quality", r.quality}, {"max_width", r.max_width}};
}

void from_json(const nlohmann::json& j, CameraSnapshotRequest& r) {
  r.camera = j.value("camera", "");
  r.id = j.value("id", "");
  r.quality = j.value("quality", 80);
  r.max_width = j.value("max_width", 0);
  if (r.quality < 1 || r.quality > 100) throw std::invalid_argument("quality " + std::to_string(r.quality) + " is not 1..100");
  if (r.max_width < 0) throw std::invalid_argument("max_width " + std::to_string(r.max_width) + " is negative");
}

void to_json(nlohmann::json& j, const CameraSnapshot& s) {
  j = {{"camera", s.camera}, {"id", s.id},         {"index", s.index},          {"width", s.width},
       {"height", s.height}, {"format", "jpeg"}, {"jpeg", to_base64(s.jpeg)}, {"error", s.error}};
  j["cameras"] = s.cameras;
}

void from_json(const nlohmann::json& j, CameraSnapshot& s) {
  j.at("camera").get_to(s.camera);
  s.id = j.value("id", "");
  s.index = j.value("index", std::int64_t{-1});
  s.width = j.value("width", 0);
  s.height = j.value("height", 0);
  s.jpeg = from_base64(j.value("jpeg", ""));
  s.error = j.value("error", "");
  s.cameras = j.value("cameras", std::vector<std::string>{});
}

}  // namespace dubravka
