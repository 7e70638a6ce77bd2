#pragma once
// The recording format: tests/recorded_sessions/<name>/session.json plus camera videos (any container
// OpenCV's FFMPEG backend reads), 16 kHz mono microphone WAVs and an optional expected.json.
// docs/recording-format.md describes every field.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "dubravka/core/diagnostic.hpp"
#include "dubravka/core/time.hpp"

namespace dubravka {

inline constexpr std::string_view kSessionFormat = "dubravka-session";
inline constexpr int kSessionVersion = 1;
inline constexpr int kSessionSampleRate = 16000;

struct Rect {
  int x = 0, y = 0, width = 0, height = 0;
  bool operator==(const Rect&) const = default;
};

struct UserArea {
  std::string name;  // "left", "right"
  Rect rect;         // in camera pixels
};

struct CameraSpec {
  std::string id;
  std::filesystem::path file;  // absolute after loading
  double fps = 0;
  int width = 0, height = 0;
  Duration start_offset{};     // from the session start to frame 0
  std::vector<UserArea> areas;
  std::filesystem::path timestamps_file;  // optional: one time per frame (seconds from frame 0)
  std::vector<Duration> timestamps;       // filled from timestamps_file when given
  std::int64_t frame_count = 0;           // measured when the media is verified

  // When frame `index` was captured, relative to the session start.
  Duration frame_time(std::int64_t index) const;
};

struct MicrophoneSpec {
  std::string id;
  std::filesystem::path file;
  int sample_rate = kSessionSampleRate;
  std::string area;  // the user area this microphone serves
  Duration start_offset{};
  std::int64_t sample_count = 0;  // measured when the media is verified
};

struct Expectation {
  std::string what;             // e.g. "arrival", "departure", "users", "utterance"
  Duration from{}, to{};        // the window, relative to the session start
  nlohmann::json attributes;    // every other field of the entry (area, count, addressee, ...)
  int line = 0;                 // where it stands in expected.json
};

struct SessionExpectations {
  std::filesystem::path file;
  std::vector<Expectation> situations;
  std::vector<Expectation> actions;
};

struct Session {
  std::filesystem::path dir;
  std::filesystem::path file;  // session.json
  std::string name;
  std::string description;
  TimePoint start;
  Duration duration{};
  std::vector<CameraSpec> cameras;
  std::vector<MicrophoneSpec> microphones;
  std::optional<SessionExpectations> expected;
  std::vector<Diagnostic> warnings;  // usable, but worth a look

  const UserArea* find_area(std::string_view name) const;
};

struct SessionLoadOptions {
  // Decode every frame to find truncated or corrupt videos (slower on long recordings).
  bool decode_all_frames = true;
};

// Parses and checks session.json text alone (no file access); paths are resolved against
// `file`'s folder. Throws InputError listing every problem with its line.
Session parse_session(std::string_view text, const std::filesystem::path& file);

// Parses expected.json text; times must lie within [0, duration].
SessionExpectations parse_expectations(std::string_view text, const std::filesystem::path& file, Duration duration);

// Opens every video and WAV and checks them against the description (resolution, frame rate, sample
// rate, channels, truncation); fills frame_count and sample_count. Throws InputError.
void verify_session_media(Session& session, const SessionLoadOptions& options = {});

// A folder holding session.json (or the file itself): parse, load expected.json, verify the media.
Session load_session(const std::filesystem::path& dir_or_file, const SessionLoadOptions& options = {});

// session.json text for a description (used by the recorder and the synthetic-session generator).
nlohmann::ordered_json session_to_json(const Session& session);

}  // namespace dubravka
