#pragma once
// Users across several cameras (issue 17, item 2). Each camera has its own user areas, and its
// pipeline fuses motion and faces into that camera's users; an area seen by more than one camera (by
// name: "right" of one camera and "right" of another are the same place in front of the kiosk) holds
// one user, present while any working camera that sees the area says so. A camera that stops (failed,
// ended) no longer counts: its areas are left to the other cameras, and an area that no working camera
// sees keeps what it last showed (unknown is not gone, as with black frames).
#include <map>
#include <string>
#include <vector>

#include "dubravka/core/perception_messages.hpp"

namespace dubravka::perception {

class CameraFusion {
 public:
  // The cameras in order of preference (the first one's face decides the attention when two see it)
  // and the names of each one's areas.
  explicit CameraFusion(std::vector<std::pair<std::string, std::vector<std::string>>> cameras);

  // A camera's full current picture (its pipeline's state after a frame); returns the fused changes to
  // publish, one per change with the full state, usually none.
  std::vector<Users> update(const std::string& camera, const Users& seen);
  // The camera stopped (failed or ended) or works again; returns the fused changes.
  std::vector<Users> stopped(const std::string& camera);
  std::vector<Users> started(const std::string& camera);

  Users state() const;  // the fused picture (event "")
  std::vector<std::string> working() const;  // the cameras that count, in order

 private:
  struct Camera {
    std::string id;
    std::vector<std::string> areas;
    bool working = true;
    bool seen = false;  // has reported at least once
    std::map<std::string, UserState> users;
  };
  std::vector<Users> refresh();
  Users snapshot(const std::string& event, const std::string& area) const;

  std::vector<Camera> cameras_;
  std::vector<UserState> fused_;  // one per area, left first
};

}  // namespace dubravka::perception
