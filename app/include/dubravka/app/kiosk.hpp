#pragma once
// The kiosk's pipeline on one bus: perception and ASR (publishing input.*) -> dialogue -> realizer ->
// render. This object owns the stages after the inputs; the command that creates it connects the sources
// (live devices or a recorded session) and calls tick() as time passes.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "dubravka/core/bus.hpp"
#include "dubravka/core/clock.hpp"
#include "dubravka/core/behaviour_messages.hpp"

namespace dubravka::app {

struct KioskOptions {
  std::filesystem::path script;         // the dialogue script, e.g. scripts/dubrovnik.aiml
  std::string character = "dubravka";
  std::uint32_t seed = 1;               // for the script's <random>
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

  std::vector<SpokenLine> spoken() const;
  std::string dialogue_state() const;
  bool realizer_idle() const;

  struct Stages;

 private:
  std::unique_ptr<Stages> stages_;
};

}  // namespace dubravka::app
