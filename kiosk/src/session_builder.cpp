#include "dubravka/kiosk/session_builder.hpp"

#include <fstream>

#include "session_builder_parts.hpp"

namespace dubravka::kiosk {

Session build_session(const std::filesystem::path& scenario_file, const std::filesystem::path& dir,
                      const SessionBuildOptions& options) {
  const scenario::Scenario sc = scenario::load(scenario_file);
  std::filesystem::create_directories(dir);
  Session s;
  s.dir = std::filesystem::absolute(dir);
  s.file = s.dir / "session.json";
  s.name = sc.name;
  s.description = sc.description;
  s.start = *parse_iso8601(sc.start_time);
  s.duration = from_seconds(sc.duration);
  for (const auto& c : sc.cameras) {
    CameraSpec cam;
    cam.id = c.id;
    cam.file = s.dir / ("camera_" + c.id + ".mp4");
    cam.fps = sc.fps;
    cam.width = sc.width;
    cam.height = sc.height;
    cam.areas = c.areas;
    s.cameras.push_back(cam);
  }
  for (const char* area : {"left", "right"})
    s.microphones.push_back(MicrophoneSpec{area, s.dir / ("mic_" + std::string(area) + ".wav"), kSessionSampleRate, area, {}, 0});
  s.expected = SessionExpectations{s.dir / "expected.json", {}, {}};

  // Audio first: the lines' measured lengths anchor the expected actions.
  const auto lines = builder::write_microphones(sc, s.dir);
  const auto presence = builder::presence(sc);
  const auto expected = builder::expectations(sc, presence, lines);
  bool have_videos = options.keep_videos;
  for (const auto& cam : s.cameras) have_videos = have_videos && std::filesystem::exists(cam.file);
  if (!have_videos) builder::write_videos(sc, s.dir);
  std::ofstream(s.dir / "expected.json") << expected.dump(2) << "\n";
  auto j = session_to_json(s);
  // Where it came from, and whether it may tune anything (held-out sessions only measure).
  j["heldout"] = sc.heldout;
  j["built_from"] = scenario_file.filename().string();
  std::ofstream(s.file) << j.dump(2) << "\n";
  return load_session(s.dir);
}

}  // namespace dubravka::kiosk
