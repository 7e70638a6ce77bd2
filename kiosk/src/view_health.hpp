#pragma once
// The health overlay of the kiosk view (issue 19, optional): the latest kiosk.health as a small text
// panel in the bottom left corner, queued into a render::Overlay (which knows nothing of what it draws).
// Reports are kept with their times so that a video shows at frame time t the report in force then.
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "dubravka/core/bus.hpp"
#include "dubravka/core/health_messages.hpp"
#include "dubravka/render/overlay.hpp"

namespace dubravka::kiosk {

// The panel's lines for a report (also what a test reads).
std::vector<std::string> health_lines(const Health& health);

class HealthPanel {
 public:
  explicit HealthPanel(Bus& bus);  // subscribes inline to kiosk.health
  ~HealthPanel();
  // Queues the panel for a frame of `width` x `height`: the report in force at `t` (nullopt: the newest),
  // forgetting older ones. Nothing before the first report.
  void queue(render::Overlay& overlay, int width, int height, std::optional<TimePoint> t = std::nullopt);

 private:
  std::mutex mutex_;
  std::deque<std::pair<TimePoint, Health>> reports_;
  std::optional<Health> shown_;
  void fit(render::Overlay& overlay, int width, int height);
  cv::Size fitted_for_;  // the frame size lines_ and box_ were fitted to ({}: not yet)
  std::vector<std::string> lines_;
  cv::Rect2f box_;
  float text_ = 0, step_ = 0, pad_ = 0;
  Subscription subscription_;
};

}  // namespace dubravka::kiosk
