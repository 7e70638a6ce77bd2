#pragma once
// `dubravka component inputs|perception|asr|dialogue|realizer|render`: one part of the kiosk as its own process
// on the kiosk's MQTT bus (docs/mqtt.md, "Components as processes").
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dubravka/core/bus.hpp"
#include "dubravka/core/clock.hpp"
#include "dubravka/kiosk/kiosk.hpp"
#include "dubravka/kiosk/kiosk_view.hpp"

namespace dubravka::app {

struct ComponentOptions {
  std::string name;       // inputs (perception and ASR), perception, asr, dialogue, realizer
  std::string bus;        // mqtt://host:port/kiosk
  std::string session;    // inputs: the recorded session whose cameras and microphones are read
  bool lockstep = false;  // inputs: wait for the dialogue to settle each step (a deterministic replay)
  double speed = 0;       // inputs: 0 as fast as the others follow, 1 real time
  int block_ms = 20;
  bool no_faces = false;
  std::string script;     // dialogue
  std::string voice = "en+f3";
  std::string timing = "exact";
  double wait_s = 120;    // how long to wait for the others (start) and for each step
  std::vector<std::string> await;  // inputs: components whose ready is also waited for (e.g. render)
  std::string out;        // render: the video to write
  kiosk::ViewOptions view;  // render: its size, rate, framing, quality
  double seconds = 0;     // render: stop after this long (0: at the session's end); inputs live: likewise
  // Live (split_live.cpp): the inputs read devices instead of a session; the others run on the wall clock
  // and tick themselves.
  bool live = false;                 // dialogue, realizer, render
  std::vector<std::string> cameras;  // inputs live: --camera specs (as `run`)
  std::vector<std::string> mics;     // inputs live: --mic AREA=DEVICE
  std::string areas;                 // inputs live: the first camera's user areas
  std::string config;                // inputs live: the kiosk configuration's devices instead
  double health_interval_s = 0;      // inputs live: seconds between kiosk.health reports (0: the configuration's)
  bool no_audio = false;             // realizer live: her voice not played
  std::string audio_device;          // realizer live: the loudspeaker
  bool window = false;               // render live: in a window instead of --out
  bool fullscreen = false;
};

// Set by SIGINT and SIGTERM: the component stops.
extern std::atomic<bool> g_component_stop;

int run_input_component(const ComponentOptions& options);  // split_inputs.cpp
int run_stage_component(const ComponentOptions& options);  // split_stages.cpp
int run_render_component(const ComponentOptions& options);  // split_render.cpp
int run_live_inputs(const ComponentOptions& options);  // split_live.cpp
int run_live_stage(const ComponentOptions& options);   // split_live.cpp

// The dialogue's or the realizer's stage options from the component's (script, voice, timing, poses).
kiosk::KioskOptions stage_options(const ComponentOptions& options, bool is_dialogue);

// The dialogue's or the realizer's stages on `bus`; null after printing why they cannot be built
// (a script's problems with file:line, or the reason) prefixed by `who`.
std::unique_ptr<kiosk::Kiosk> build_stage_or_say(Bus& bus, Clock& clock, const kiosk::KioskOptions& options, const std::string& who);

class SplitLink;
// A dialogue's or realizer's stage component at its end: its "end" control's detail (the clock offsets;
// the dialogue's state and utterance count) and its last line "<who>: done[, N utterance(s), state S]".
nlohmann::json stage_end_detail(kiosk::Kiosk& kiosk, bool is_dialogue, SplitLink& link);
void say_stage_done(kiosk::Kiosk& kiosk, bool is_dialogue, const std::string& who);

// The roles that read a recording or devices (their ticks are the session clock).
bool is_source_role(const std::string& role);

}  // namespace dubravka::app
