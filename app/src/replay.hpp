#pragma once
// Replaying a recorded session through the kiosk's whole pipeline: shared by `dubravka replay` and
// `dubravka run` (which replays the bundled session when no camera is present).
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "dubravka/core/session.hpp"
#include "dubravka/kiosk/gaze_share.hpp"
#include "dubravka/kiosk/kiosk_view.hpp"

namespace dubravka::kiosk {
class SessionCheck;
class TimelineRecorder;
}  // namespace dubravka::kiosk

namespace dubravka::app {

struct ReplayArgs {
  std::string session;
  std::string log;
  std::string bus = "local";
  double speed = 0;
  int block_ms = 20;
  bool quick = false;
  std::string script;
  bool no_dialogue = false;
  bool transcript = false;
  bool no_perception = false;
  bool no_faces = false;
  bool no_asr = false;
  bool check = false;
  std::string audio_out;   // the agent's voice as a WAV on the session's time base
  std::string timeline;    // the session timeline page (HTML) to write
  std::string voice = "en+f3";
  std::string timing = "exact";
  std::vector<int> fail_utterances;  // fault injection: these utterances' speech synthesis fails
  // Seen: the replay drawn into a video with her voice (--out), or in a window (--window).
  std::string video_out;
  bool window = false;
  bool fullscreen = false;
  std::string screenshot;  // window: the last frame drawn, as PNG
  kiosk::ViewOptions view;
  // The components as separate processes on a broker (split_replay.cpp).
  bool split = false;
};

// The options that draw the replay (--out, --window, --inset, ...), shared by `replay` and `run`.
void add_view_options(CLI::App& cmd, ReplayArgs& args);

// Prints what happened; 0 when the replay was clean (and --check met), 1 otherwise, 2 for bad input.
int run_replay(const ReplayArgs& args);
int run_replay_split(const ReplayArgs& args);

// The recorded session at `path`; nullopt after printing "<who>: cannot use the session:" and each
// problem (file, line, reason) on standard error.
std::optional<Session> load_session_or_say(const std::string& path, const SessionLoadOptions& options, const std::string& who);

// The end of a replay's report, one process or split: the check against expected.json (printed with
// --check) and the timeline page (--timeline). Returns how many expectations were not met; a page that
// cannot be written sets `status` to 1.
int report_check_and_timeline(const Session& session, const ReplayArgs& args, kiosk::SessionCheck* check,
                              kiosk::TimelineRecorder* timeline, std::ostream& out, int& status);

// "gaze: on the addressee N % of S s spoken to one visitor (K line(s))", when she spoke to one visitor.
void report_speaking_gaze(const kiosk::SpeakingGaze& gaze, std::ostream& out);

}  // namespace dubravka::app
