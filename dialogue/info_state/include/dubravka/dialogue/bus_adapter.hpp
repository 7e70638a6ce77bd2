#pragma once
// Connects an Engine to the bus: perception, ASR and realizer messages in, utterances, BML and the
// recognition grammar out. The engine itself never sees a payload type of another module; this is the
// one place that knows what input.users or input.speech.recognized look like.
//
// Users messages are compared with the last picture seen, so an arrival, departure or change of
// attention becomes exactly one event even when perception repeats its state. Looking at the other
// visitor counts as attention away from the agent (thesis 5.3.1: the visitors talk among themselves).
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dubravka/core/bus.hpp"
#include "dubravka/core/clock.hpp"
#include "dubravka/dialogue/engine.hpp"

namespace dubravka::dialogue {

struct BusAdapterOptions {
  std::string source = "dialogue";
  // false: `engine` was made with EngineOptions::bus = &bus and publishes its own outputs (at once).
  // true: the engine has no bus and the adapter speaks for it, as a kiosk needs (see speaks below).
  bool speaks = false;
  // A state saved by save() (null: a fresh start): the engine and the adapter continue from it before
  // anything is heard or published (a dialogue process restarted mid-session). The constructor throws
  // std::invalid_argument naming what does not fit; the engine is then unchanged.
  nlohmann::json resume;
  // A visitor who cuts in while she speaks: once his voice has lasted this long (from its start, or from
  // her first sample when she began after him) she pauses and looks at him until his result comes, then
  // answers or goes on where she stopped. Zero: she talks on until the result.
  Duration barge_in_grace = kBargeInGrace;
  // Chosen on the author sessions' voice activity as the adapter sees it (the end of a voice is known
  // ~0.48 s after it, the endpointer's end silence): non-speech (a cough, a door, music, her echo: none
  // may stop her) was active for at most 1.40 s, questions for at least 1.60 s (bus_adapter_barge_in.cpp).
  static constexpr Duration kBargeInGrace = std::chrono::milliseconds(1500);
};

// When the adapter speaks:
// - output.bml goes out at once, except that while a visitor speaks (input.speech.activity) a line
//   of normal priority waits for the end of the visitor's speech: she does not start talking over
//   a visitor; the script's interrupt priority takes the turn at once.
// - An interruption replaces what is being said (BML REPLACE): the engine resumes it from the
//   sentence that was cut off, so the realizer does not resume the paused block a second time.
// - dialogue.utterance is published when the line's speech starts, with that time as its origin (the
//   realizer's planned time of the first audio sample); a line that never plays is never published,
//   and a block without words is no utterance.
// - Gaze while listening: when a visitor starts speaking while she is silent she turns to them, and a
//   newcomer she does not greet at once gets a glance.
// - The script's timers stand still while a visitor speaks (Engine::hold_timers).
// - Barge-in: a visitor's voice over hers for BusAdapterOptions::barge_in_grace pauses her (a
//   high-priority BML block looking at him); his result ends the pause once no visitor is speaking (a
//   collision: the other may still be; an answer decided meanwhile waits too): the answer replaces the
//   paused line (which the engine resumes from its sentence), or, with no answer, the line goes on.
// - Side talk (bus_adapter_side_talk.cpp): speech said while its speaker faces the other visitor for
//   most of it is addressed to him, not to her: its result is not answered (neither as a question nor
//   as "please repeat"), and it does not pause her. Their turned heads already count as attention away.
class BusAdapter {
 public:
  // The adapter publishes dialogue.grammar at once (the first state) and whenever the state changes.
  BusAdapter(Engine& engine, Bus& bus, Clock& clock, std::string source = "dialogue");
  BusAdapter(Engine& engine, Bus& bus, Clock& clock, BusAdapterOptions options);
  ~BusAdapter();
  BusAdapter(const BusAdapter&) = delete;
  BusAdapter& operator=(const BusAdapter&) = delete;

  // Fires the script's timers that are due; the application calls this on every tick of its loop.
  void poll();
  // Events handed to the engine so far, in order (for the event log and tests).
  std::vector<InputEvent> events() const;
  // The engine's state and the adapter's (the visitors seen, results awaited, lines not yet spoken or
  // held, who is speaking, a barge-in pause in progress) as JSON, for BusAdapterOptions::resume (bus_adapter_state.cpp).
  nlohmann::json save() const;

 private:
  void on_message(const Message& m);
  void dispatch(const Message& m);
  void drain();
  bool handle(const InputEvent& e);  // true when the agent says something
  void publish_grammar_if_changed();
  void absorb_users(const Message& m);
  void speak(std::vector<Output> outs);
  void send_bml(const Output& out);
  void send_own_bml(const std::string& body);
  void on_activity(const std::string& area, bool speaking, TimePoint origin);
  void pause_for_barge_in();
  void end_listening(const std::string& area);
  void finish_listening();
  void send_own_bml(const std::string& body, BmlPriority priority, const std::string& attributes);
  void side_talk_attention(const std::string& area, const std::string& attention, TimePoint origin);
  void side_talk_voice(const std::string& area, bool speaking, TimePoint origin);
  bool side_talk_result(const std::string& area);
  void release_held();
  bool visitor_turn() const;
  void result_for(const std::string& area);
  void update_hold();
  void restore(const nlohmann::json& saved);

  struct Seen {
    bool present = false;
    bool away = false;
    bool observer = false;  // somebody watching from farther back
    std::string attention;  // the last one known: "agent", "other", "away" ("" before a face is seen)
  };

  Engine& engine_;
  Bus& bus_;
  Clock& clock_;
  std::string source_;
  // Messages arrive on the publishers' threads, and also from inside handle(): the engine's BML goes to
  // an inline realizer whose feedback comes straight back here. Such a message waits in `pending_` until
  // the current one is done, so events reach the engine one at a time and in order.
  mutable std::recursive_mutex mutex_;
  std::deque<Message> pending_;
  bool draining_ = false;
  std::map<std::string, Seen> areas_;
  std::string grammar_state_;
  bool grammar_sent_ = false;
  std::vector<InputEvent> events_;
  std::vector<Subscription> subscriptions_;
  bool speaks_ = false;
  std::map<std::string, Utterance> unspoken_;  // by block id: lines whose speech has not started
  std::vector<Output> held_;                   // lines waiting for a visitor to finish speaking
  std::map<std::string, bool> talking_;        // visitors' voice activity by area
  // Areas whose speech ended and whose recognition result has not come yet: how many, since when.
  // Until it comes it is still the visitor's turn (her timers wait, she does not start a line).
  struct Awaited {
    int count = 0;
    TimePoint since;
  };
  std::map<std::string, Awaited> awaiting_;
  bool timers_held_ = false;
  std::map<std::string, bool> agent_speaking_; // blocks whose speech has started and not ended
  int own_blocks_ = 0;
  // Barge-in (bus_adapter_barge_in.cpp): when each visitor's speech and each block's speech began, and
  // the pause she is in while a visitor speaks over her (its BML block and the visitor's area).
  Duration barge_in_grace_;
  std::map<std::string, TimePoint> voice_since_;
  std::map<std::string, TimePoint> speech_since_;
  struct Listening {
    std::string block, area;
    bool over = false;  // his result came: it ends when no visitor is speaking
  };
  std::optional<Listening> listening_;
  // Side talk: per area, how long the voice in progress has faced the other visitor, and for each
  // ended voice whose result has not come yet whether it was side talk (oldest first).
  struct Addressee {
    TimePoint start, mark;
    Duration other{};
    bool open = false;
    std::deque<bool> side;
  };
  std::map<std::string, Addressee> addressee_;
};

}  // namespace dubravka::dialogue
