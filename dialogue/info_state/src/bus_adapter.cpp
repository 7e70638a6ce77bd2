#include "dubravka/dialogue/bus_adapter.hpp"

#include <spdlog/spdlog.h>

#include "dubravka/core/behaviour_messages.hpp"
#include "dubravka/core/message.hpp"
#include "dubravka/core/message_types.hpp"
#include "dubravka/core/perception_messages.hpp"
#include "dubravka/core/speech_messages.hpp"

namespace dubravka::dialogue {

BusAdapter::BusAdapter(Engine& engine, Bus& bus, Clock& clock, std::string source)
    : engine_(engine), bus_(bus), clock_(clock), source_(std::move(source)) {
  SubscribeOptions inline_delivery;
  inline_delivery.delivery = Delivery::Inline;
  auto handler = [this](const Message& m) { on_message(m); };
  for (const char* pattern : {"input.users", "input.speech.recognized", "input.speech.unrecognized",
                              "input.speech.collision", "realizer.feedback"}) {
    subscriptions_.push_back(bus_.subscribe(pattern, handler, inline_delivery));
  }
  std::lock_guard lock(mutex_);
  publish_grammar_if_changed();
}

BusAdapter::~BusAdapter() {
  for (auto& s : subscriptions_) s.unsubscribe();
}

void BusAdapter::poll() {
  std::lock_guard lock(mutex_);
  if (draining_) return;  // called back from a handler: the timers are looked at again next tick
  draining_ = true;
  engine_.poll();
  publish_grammar_if_changed();
  drain();
  draining_ = false;
}

void BusAdapter::drain() {
  while (!pending_.empty()) {
    Message next = std::move(pending_.front());
    pending_.pop_front();
    try {
      dispatch(next);
    } catch (const std::exception& e) {  // one bad message must not stop the conversation
      spdlog::error("dialogue: {} message from '{}' not handled: {}", next.type, next.source, e.what());
    }
  }
}

std::vector<InputEvent> BusAdapter::events() const {
  std::lock_guard lock(mutex_);
  return events_;
}

void BusAdapter::on_message(const Message& m) {
  std::lock_guard lock(mutex_);
  pending_.push_back(m);
  if (draining_) return;
  draining_ = true;
  drain();
  draining_ = false;
}

void BusAdapter::dispatch(const Message& m) {
  InputEvent e;
  e.time = m.origin;
  if (m.type == types::kUsers) {
    absorb_users(m);
  } else if (const auto* r = m.get<SpeechRecognized>()) {
    e.kind = EventKind::Speech;
    e.area = r->area;
    e.text = r->text;
    handle(e);
  } else if (const auto* u = m.get<SpeechUnrecognized>()) {
    e.kind = EventKind::Unrecognized;
    e.area = u->area;
    handle(e);
  } else if (m.get<SpeechCollision>()) {
    e.kind = EventKind::Collision;
    handle(e);
  } else if (const auto* f = m.get<RealizerFeedback>()) {
    // The end of a block is the end of the utterance it carries.
    if (f->kind == "blockProgress" && f->id == f->block + ":end") {
      e.kind = EventKind::Finished;
      e.value = f->block;
      handle(e);
    }
    // A sentence began: "<block>:speech1:w<index>" (the marks the engine's BML puts at sentence starts).
    const std::string mark = f->block + ":speech1:w";
    if (f->kind == "syncPointProgress" && f->id.rfind(mark, 0) == 0) {
      try {
        engine_.progress(f->block, std::stoul(f->id.substr(mark.size())));
      } catch (const std::exception&) {
        // a mark of the author's own with another name: not a sentence start
      }
    }
  } else {
    spdlog::warn("dialogue: '{}' message from '{}' without a readable payload, ignored", m.type, m.source);
  }
}

void BusAdapter::absorb_users(const Message& m) {
  const auto* users = m.get<Users>();
  if (!users) {
    spdlog::warn("dialogue: input.users from '{}' without a readable payload, ignored", m.source);
    return;
  }
  for (const auto& u : users->users) {
    if (u.area != "left" && u.area != "right") continue;
    Seen& seen = areas_[u.area];
    InputEvent e;
    e.time = m.origin;
    e.area = u.area;
    if (u.present != seen.present) {
      seen.present = u.present;
      seen.away = false;
      e.kind = u.present ? EventKind::Arrive : EventKind::Leave;
      handle(e);
    }
    // Unknown attention (no face seen) leaves the last judgement standing.
    if (u.present && !u.attention.empty()) {
      bool away = u.attention != "agent";
      if (away != seen.away) {
        seen.away = away;
        e.kind = EventKind::Attention;
        e.value = away ? "away" : "toward";
        handle(e);
      }
    }
  }
}

void BusAdapter::handle(const InputEvent& e) {
  events_.push_back(e);
  engine_.handle(e);
  publish_grammar_if_changed();
}

void BusAdapter::publish_grammar_if_changed() {
  if (grammar_sent_ && engine_.state() == grammar_state_) return;
  grammar_sent_ = true;
  grammar_state_ = engine_.state();
  auto g = engine_.grammar();
  RecognitionGrammar out;
  out.name = grammar_state_;
  out.jsgf = g.jsgf;
  out.keywords = g.keywords;
  out.sentences = g.sentences;
  bus_.publish(make_message(std::move(out), source_, clock_.now(), clock_));
}

}  // namespace dubravka::dialogue
