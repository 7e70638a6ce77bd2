#pragma once
// The kiosk's pipeline on one bus: perception and ASR (publishing input.*) -> dialogue -> realizer ->
// render. This object owns the stages after the inputs; the command that creates it connects the sources
// (live devices or a recorded session) and calls tick() as time passes.
#include <filesystem>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dubravka/core/bus.hpp"
#include "dubravka/core/clock.hpp"
#include "dubravka/core/behaviour_messages.hpp"

namespace dubravka::kiosk {

struct KioskOptions {
  std::filesystem::path script;         // the dialogue script, e.g. scripts/dubrovnik.aiml
  std::string character = "dubravka";
  std::uint32_t seed = 1;               // for the script's <random>
  // Speech: espeak-ng voice and word timing ("exact", "predicted", "predicted+corrected", "estimated").
  std::string voice = "en+f3";
  std::string timing = "exact";
  // Live playback device (name or index; "" the default); `play_audio` false stays silent (replays).
  bool play_audio = false;
  std::string audio_device;
  bool keep_audio = false;              // mix everything said into one buffer (agent_audio())
  double pose_fps = 25;                 // realizer.pose at this rate (what a view draws, what the gaze checks read); 0: none
  // Fault injection (tests, drills): the speech synthesis of these utterances fails (1 = the first
  // spoken); the kiosk reports a kiosk.fault for "speech" and clears it when she is heard again.
  std::vector<int> fail_utterances;
  // Lines kept for spoken() (0: all, for replays and their transcripts). A kiosk that runs for months
  // keeps the latest few: every line is in the event log.
  std::size_t keep_lines = 0;
  // When the last visitor has gone and she has finished speaking, the heap's freed pages go back to
  // the system (release_free_memory): a kiosk that runs for months does not keep every visit's peak.
  bool release_memory_after_visits = true;
  // Which stages this kiosk object runs (components as processes, docs/mqtt.md): the dialogue alone
  // (its BML goes to a realizer elsewhere) or the realizer alone (it realizes the BML it hears).
  bool dialogue = true;
  bool realizer = true;
  // The dialogue's state as dialogue_snapshot() gave it (a dialogue process restarted mid-session):
  // the dialogue goes on from it. One that cannot be used is named in warnings() and she starts afresh.
  std::string resume_dialogue;
};

// What the agent said, for transcripts and session checks.
struct SpokenLine {
  TimePoint time;
  Utterance utterance;
};

class Kiosk {
 public:
  // Throws InputError naming every problem when the script cannot be used: the kiosk refuses to start.
  Kiosk(Bus& bus, Clock& clock, KioskOptions options);
  ~Kiosk();
  Kiosk(const Kiosk&) = delete;
  Kiosk& operator=(const Kiosk&) = delete;

  // Fires the script's timers and realizes what has become due at clock.now().
  void tick();
  // Ticks on every camera frame (a recorded session's or a live camera's time base).
  void tick_on_frames();

  std::vector<SpokenLine> spoken() const;  // the lines kept (all, unless keep_lines)
  // Lines are numbered from 0 as they are spoken: the ones still kept from number `first` on; `next`
  // (when given) gets the number the next line will have.
  std::vector<SpokenLine> spoken_from(std::size_t first, std::size_t* next = nullptr) const;
  std::size_t spoken_count() const;
  // What the agent said as one buffer on the realizer's time base (keep_audio); empty otherwise.
  std::vector<std::int16_t> agent_audio(int* sample_rate) const;
  std::vector<std::string> warnings() const;
  std::string dialogue_state() const;
  // The dialogue's whole state (engine and bus adapter) as JSON text, for KioskOptions::resume_dialogue;
  // "" without a dialogue. Call it on the thread that ticks, between messages.
  std::string dialogue_snapshot() const;
  bool realizer_idle() const;
  // Visits ended (the last visitor gone, the agent silent) and the freed memory given back then.
  int visits_ended() const;
  double memory_released_mb() const;

  // Script reloading (issue 19, script_watch.cpp): checks `file` and, when usable, lets it take over at
  // the next idle moment (the agent silent, no visitor speaking), from its first state. Throws
  // InputError naming every problem; the running script then stays.
  void stage_script(const std::filesystem::path& file);
  bool script_pending() const;
  // Called (on the ticking thread) when a staged script has taken over.
  void on_script_swapped(std::function<void(const std::filesystem::path&)> callback);

  struct Stages;

 private:
  std::unique_ptr<Stages> stages_;
};

}  // namespace dubravka::kiosk
