#pragma once
// The camera inset of the kiosk view: what the first camera saw at a given moment, with its user areas,
// the faces tracked on that frame (coloured by attention), the users present and who was speaking, kept
// from the bus and drawn with OpenCV into a corner of a rendered frame.
#include <deque>
#include <map>
#include <mutex>
#include <vector>

#include <opencv2/core.hpp>

#include "dubravka/core/bus.hpp"
#include "dubravka/core/perception_messages.hpp"
#include "dubravka/core/session.hpp"

namespace dubravka::kiosk {

class InsetState {
 public:
  // Subscribes inline (a copy of each camera frame at `thumb_width`, the rest as it is).
  InsetState(Bus& bus, std::vector<CameraSpec> cameras, int thumb_width);
  ~InsetState();

  // Draws the picture at time t into the top right corner of `frame`, and forgets what came before it.
  void draw(cv::Mat& frame, TimePoint t);

 private:
  struct Shot {
    TimePoint origin;
    cv::Mat image;  // thumbnail
    double scale = 1;
    std::vector<FaceOrientation> faces;
  };
  template <class T>
  struct Stamped {
    TimePoint origin;
    T value;
  };
  std::string camera_;  // the camera shown
  std::vector<UserArea> areas_;
  int thumb_width_;
  std::mutex mutex_;
  std::deque<Shot> shots_;
  std::deque<Stamped<Users>> users_;
  std::deque<Stamped<std::pair<std::string, bool>>> speech_;  // area, speaking
  std::map<std::string, bool> speaking_;                      // as of the last drawn time
  std::vector<Subscription> subscriptions_;
};

}  // namespace dubravka::kiosk
