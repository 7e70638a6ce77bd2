#pragma once
// Shared helpers of the render suites: the models (loaded once), the reference poses, image checks.
#include <filesystem>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "dubravka/render/model.hpp"
#include "dubravka/render/offscreen.hpp"
#include "dubravka/render/rig.hpp"

namespace dubravka::render::test {

std::filesystem::path assets();           // shared/assets
std::filesystem::path dubravka_glb();
std::filesystem::path data_dir();         // tests/render/data
std::filesystem::path out_dir();          // build/.../render_out (renders written for a person to look at)
std::shared_ptr<const Model> dubravka();  // loaded once per process

// Software rendering with fixed settings so that reference images are stable.
void pin_software_rendering();
// One offscreen renderer per process (llvmpipe), resized as needed.
OffscreenRenderer& offscreen(cv::Size size);

// The reference poses (item "what it must show" of issue 6).
CharacterPose neutral_pose(const Model& m);
CharacterPose smile_pose(const Model& m);    // AU12 + AU6: smile corners and cheek raise (squint)
CharacterPose viseme_pose(const Model& m);   // an open "AA" with the jaw open
CharacterPose gaze_left_pose(const Model& m);
CharacterPose gesture_pose(const Model& m);  // right arm raised mid-gesture, palm up

// Saves an image for inspection under out_dir().
void save(const std::string& name, const cv::Mat& image);

}  // namespace dubravka::render::test
