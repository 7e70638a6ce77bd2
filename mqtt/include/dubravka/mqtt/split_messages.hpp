#pragma once
// The messages that let the kiosk's parts run as separate processes over the broker and still decide
// exactly what one process decides (docs/mqtt.md, "Components as processes").
//
// Time: no component reads the wall clock in a replay. The process that reads the recording holds the
// session clock; before anything it sends at a new time it sends a split.tick whose origin is that time.
// Each downstream process follows one upstream's ticks (the dialogue the inputs', the realizer the
// dialogue's), so every message is handled at the session time it would have had in one process.
//
// Order: after each recorded frame, and after each audio block that made the inputs say something, the
// inputs send a split.step and wait until the dialogue answers it settled. The dialogue passes the step
// to the realizer; when the realizer's answer shows that the dialogue had reacted to what the realizer
// said (more BML), the round goes again. So the microphones' next block is heard with the grammar and
// the agent's voice that one process would have had.
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "dubravka/core/message_registry.hpp"

namespace dubravka::mqtt {

// The sender's clock is at this message's origin.
struct ClockTick {
  static constexpr std::string_view kType = "split.tick";
  std::string from;  // the sender's role: inputs, perception, asr, dialogue, realizer
};
void to_json(nlohmann::json& j, const ClockTick& t);
void from_json(const nlohmann::json& j, ClockTick& t);

// One step of the lockstep replay (its origin: the session time of the step).
struct SplitStep {
  static constexpr std::string_view kType = "split.step";
  std::string from;
  std::uint64_t n = 0;   // the inputs' step number
  bool frame = false;    // a camera frame: the kiosk's stages tick (timers, realizer, poses)
  int round = 0;         // dialogue -> realizer rounds within the step
  bool settled = false;  // the dialogue's last answer: nothing more comes of this step
};
void to_json(nlohmann::json& j, const SplitStep& s);
void from_json(const nlohmann::json& j, SplitStep& s);

// Start, end and the rest: "hello" (the inputs, with the session's start in detail.start_ns), "ready"
// (a component that has built its stages), "end" (what a component did, in detail), "end_of_stream"
// (detail.source: a source that will publish nothing more).
struct SplitControl {
  static constexpr std::string_view kType = "split.control";
  std::string from;
  std::string what;
  nlohmann::json detail = nlohmann::json::object();
};
void to_json(nlohmann::json& j, const SplitControl& c);
void from_json(const nlohmann::json& j, SplitControl& c);

// The agent's voice with its samples (output.audio.block carries metadata only on the broker): the
// realizer sends it to the ASR, which uses it to tell the loudspeaker from a visitor.
struct AgentPcm {
  static constexpr std::string_view kType = "output.audio.pcm";
  int sample_rate = 22050;
  std::vector<std::int16_t> samples;
};
void to_json(nlohmann::json& j, const AgentPcm& a);
void from_json(const nlohmann::json& j, AgentPcm& a);

// Clock offsets between the machines (wall clocks; never used to decide, only measured and reported):
// each component sends a split.probe now and then; every other one answers at once with its own wall
// time; the round trip gives the offset (Cristian: theirs - (sent + back) / 2), the one with the
// shortest round trip of the last few kept.
struct ClockProbe {
  static constexpr std::string_view kType = "split.probe";
  std::string from;
  std::string to;            // "" for a probe; the prober's role in an answer
  std::uint64_t id = 0;
  std::int64_t sent_ns = 0;  // the prober's wall clock when sent
  std::int64_t seen_ns = 0;  // the answerer's wall clock when it answered (answers only)
};
void to_json(nlohmann::json& j, const ClockProbe& p);
void from_json(const nlohmann::json& j, ClockProbe& p);

// A component's estimates (retained): per other component, its clock minus ours and the round trip.
struct ClockSkew {
  static constexpr std::string_view kType = "split.clock";
  struct Peer {
    double offset_ms = 0;
    double rtt_ms = 0;
  };
  std::string from;
  std::map<std::string, Peer> peers;
};
void to_json(nlohmann::json& j, const ClockSkew& c);
void from_json(const nlohmann::json& j, ClockSkew& c);

// The dialogue's whole state (Kiosk::dialogue_snapshot), retained: sent after each step it answers
// when it has changed; a dialogue process restarted in the same run goes on from it instead of
// greeting the visitors again. `run` is the inputs' run (their hello), so an earlier run's is not used.
struct DialogueSnapshot {
  static constexpr std::string_view kType = "dialogue.state";
  std::string run;
  std::uint64_t step = 0;  // the inputs' step it had answered
  int round = 0;
  nlohmann::json state;
};
void to_json(nlohmann::json& j, const DialogueSnapshot& d);
void from_json(const nlohmann::json& j, DialogueSnapshot& d);

// The core types plus these.
MessageRegistry split_registry();

}  // namespace dubravka::mqtt
