#include "view_health.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace dubravka::kiosk {

std::vector<std::string> health_lines(const Health& h) {
  std::vector<std::string> lines;
  for (const CameraHealth& c : h.cameras) lines.push_back(fmt::format("camera {}: {:.1f} fps, {}", c.id, c.fps, c.state));
  for (const MicrophoneHealth& m : h.microphones)
    lines.push_back(fmt::format("mic {}: {:.0f} dB, {}", m.id, m.level_db, m.state));
  lines.push_back("recognizer: " + (h.recognizer.empty() ? std::string("-") : h.recognizer));
  lines.push_back(fmt::format("realizer: {} block(s), poses {:.1f}/s", h.realizer_queue, h.pose_fps));
  if (h.render_fps > 0) lines.push_back(fmt::format("drawn: {:.1f} fps", h.render_fps));
  lines.push_back(fmt::format("memory: {:.0f} MB", h.rss_mb));
  for (const std::string& s : h.stalled) lines.push_back("stalled: " + s);
  for (const std::string& f : h.faults) lines.push_back("fault: " + f);
  return lines;
}

HealthPanel::HealthPanel(Bus& bus) {
  SubscribeOptions o;
  o.name = "kiosk view health";
  o.delivery = Delivery::Inline;  // a copy under a lock
  subscription_ = bus.subscribe(std::string(Health::kType), [this](const Message& m) {
    if (const auto* h = m.get<Health>()) {
      std::lock_guard lock(mutex_);
      reports_.emplace_back(m.origin, *h);
    }
  }, o);
}

HealthPanel::~HealthPanel() { subscription_.unsubscribe(); }

void HealthPanel::queue(render::Overlay& overlay, int width, int height, std::optional<TimePoint> t) {
  {
    std::lock_guard lock(mutex_);
    while (!reports_.empty() && (!t || reports_.front().first <= *t)) {
      shown_ = std::move(reports_.front().second);
      reports_.pop_front();
      fitted_for_ = {};
    }
  }
  if (!shown_) return;
  if (fitted_for_ != cv::Size(width, height)) fit(overlay, width, height);
  overlay.rect(box_.x, box_.y, box_.width, box_.height, {0.0f, 0.0f, 0.0f, 0.65f});
  for (std::size_t i = 0; i < lines_.size(); ++i) {
    const bool bad = lines_[i].rfind("stalled:", 0) == 0 || lines_[i].rfind("fault:", 0) == 0;
    overlay.text(lines_[i], box_.x + pad_, box_.y + pad_ + float(i) * step_, text_,
                 bad ? glm::vec4{1.0f, 0.45f, 0.4f, 1.0f} : glm::vec4{0.9f, 0.95f, 0.9f, 1.0f});
  }
}

// The lines and the panel for this report and frame size (once per report, not every frame).
void HealthPanel::fit(render::Overlay& overlay, int width, int height) {
  fitted_for_ = cv::Size(width, height);
  std::vector<std::string> lines = health_lines(*shown_);
  // Small: about 1/55 of the height per line (readable on a 640x360 video), at most 60 % of the width;
  // a longer line is cut with "..." (a fault's full text is in the log).
  const float text = std::max(8.0f, std::round(float(height) / 55.0f));
  const float step = std::round(text * 1.7f), pad = std::round(text * 0.6f);
  const float most = float(width) * 0.6f - 2 * pad;
  float w = 0;
  for (std::string& l : lines) {
    if (overlay.text_width(l, text) > most) {
      while (l.size() > 4 && overlay.text_width(l + "...", text) > most) {
        // Whole UTF-8 characters only (continuation bytes are 10xxxxxx).
        while (l.size() > 1 && (static_cast<unsigned char>(l.back()) & 0xC0) == 0x80) l.pop_back();
        l.pop_back();
      }
      l += "...";
    }
    w = std::max(w, overlay.text_width(l, text));
  }
  w += 2 * pad;
  const float h = float(lines.size()) * step + 2 * pad - (step - text);
  const float x = pad, y = float(height) - h - pad;
  lines_ = std::move(lines);
  box_ = cv::Rect2f(x, y, w, h);
  text_ = text;
  step_ = step;
  pad_ = pad;
}

}  // namespace dubravka::kiosk
