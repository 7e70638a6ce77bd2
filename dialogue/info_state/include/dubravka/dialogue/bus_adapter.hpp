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
#include <string>
#include <vector>

#include "dubravka/core/bus.hpp"
#include "dubravka/core/clock.hpp"
#include "dubravka/dialogue/engine.hpp"

namespace dubravka::dialogue {

class BusAdapter {
 public:
  // `engine` must have been made with EngineOptions::bus = &bus so its outputs are published. The
  // adapter publishes dialogue.grammar at once (the first state) and whenever the state changes.
  BusAdapter(Engine& engine, Bus& bus, Clock& clock, std::string source = "dialogue");
  ~BusAdapter();
  BusAdapter(const BusAdapter&) = delete;
  BusAdapter& operator=(const BusAdapter&) = delete;

  // Fires the script's timers that are due; the application calls this on every tick of its loop.
  void poll();
  // Events handed to the engine so far, in order (for the event log and tests).
  std::vector<InputEvent> events() const;

 private:
  void on_message(const Message& m);
  void dispatch(const Message& m);
  void drain();
  void handle(const InputEvent& e);
  void publish_grammar_if_changed();
  void absorb_users(const Message& m);

  struct Seen {
    bool present = false;
    bool away = false;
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
};

}  // namespace dubravka::dialogue
