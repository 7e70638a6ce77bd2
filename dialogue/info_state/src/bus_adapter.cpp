#include "dubravka/dialogue/bus_adapter.hpp"

#include <algorithm>

#include <spdlog/spdlog.h>

#include "dubravka/core/behaviour_messages.hpp"
#include "dubravka/core/message.hpp"
#include "dubravka/core/message_types.hpp"
#include "dubravka/core/perception_messages.hpp"
#include "dubravka/core/speech_messages.hpp"

namespace dubravka::dialogue {

namespace {
// A result that never comes (a recognizer that failed) must not hold the conversation for ever.
constexpr Duration kResultWait = std::chrono::seconds(10);
}  // namespace

BusAdapter::BusAdapter(Engine& engine, Bus& bus, Clock& clock, std::string source)
    : BusAdapter(engine, bus, clock, BusAdapterOptions{std::move(source), false, {}}) {}

BusAdapter::BusAdapter(Engine& engine, Bus& bus, Clock& clock, BusAdapterOptions options)
    : engine_(engine), bus_(bus), clock_(clock), source_(std::move(options.source)), speaks_(options.speaks),
      barge_in_grace_(options.barge_in_grace) {
  if (!options.resume.is_null()) restore(options.resume);  // before anything is heard
  SubscribeOptions inline_delivery;
  inline_delivery.delivery = Delivery::Inline;
  auto handler = [this](const Message& m) { on_message(m); };
  for (const char* pattern : {"input.users", "input.speech.recognized", "input.speech.unrecognized", "input.speech.ignored",
                              "input.speech.collision", "input.speech.activity", "realizer.feedback"}) {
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
  for (auto& [area, a] : awaiting_)
    if (a.count > 0 && clock_.now() - a.since > kResultWait) {
      spdlog::warn("dialogue: no recognition result for the {} visitor's speech within {} s; going on", area,
                   std::chrono::duration_cast<std::chrono::seconds>(kResultWait).count());
      a.count = 0;
      addressee_[area].side.clear();
      end_listening(area);
    }
  update_hold();
  pause_for_barge_in();
  release_held();
  speak(engine_.poll());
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
  } else if (const auto* r = m.get<SpeechRecognized>(); r && side_talk_result(r->area)) {
    result_for(r->area);
    end_listening(r->area);  // said to the other visitor: nothing to answer
  } else if (const auto* u = m.get<SpeechUnrecognized>(); u && side_talk_result(u->area)) {
    result_for(u->area);
    end_listening(u->area);
  } else if (r) {
    e.kind = EventKind::Speech;
    e.area = r->area;
    e.text = r->text;
    e.alternatives = r->alternatives;
    result_for(r->area);
    handle(e);
    end_listening(r->area);  // after the answer, which replaces the paused line
  } else if (u) {
    e.kind = EventKind::Unrecognized;
    e.area = u->area;
    result_for(u->area);
    handle(e);
    end_listening(u->area);
  } else if (const auto* i = m.get<SpeechIgnored>()) {
    side_talk_result(i->area);  // its voice's verdict is used up
    result_for(i->area);
    end_listening(i->area);  // nothing to answer: she goes on where she stopped
  } else if (const auto* a = m.get<SpeechActivity>()) {
    on_activity(a->area, a->speaking, m.origin);
  } else if (m.get<SpeechCollision>()) {
    e.kind = EventKind::Collision;
    handle(e);
  } else if (const auto* f = m.get<RealizerFeedback>()) {
    // The end of a block is the end of the utterance it carries.
    if (f->kind == "blockProgress" && f->id == f->block + ":end") {
      agent_speaking_.erase(f->block);
      speech_since_.erase(f->block);
      e.kind = EventKind::Finished;
      e.value = f->block;
      handle(e);
    }
    // A sentence began: "<block>:speech1:w<index>" (the marks the engine's BML puts at sentence starts).
    if (f->kind == "syncPointProgress" && f->id == f->block + ":speech1:start") {
      agent_speaking_[f->block] = true;
      speech_since_[f->block] = m.origin;
      engine_.progress(f->block, 0, m.origin);
      // Said when its first sample plays: the feedback's origin is the speech's planned start.
      if (auto it = unspoken_.find(f->block); it != unspoken_.end()) {
        bus_.publish(make_message(std::move(it->second), source_, m.origin, clock_));
        unspoken_.erase(it);
      }
    }
    // Paused for a visitor speaking over her, and going on again: where a cut-off line stopped.
    if (f->kind == "blockPaused" || f->kind == "blockResumed") engine_.paused(f->block, f->kind == "blockPaused", m.origin);
    // A block removed before it began (a REPLACE, or one that could not be planned): its line was never said.
    if (f->kind == "warningFeedback" && f->id == f->block && f->xml.find(RealizerFeedback::kRemovedBeforeStarted) != std::string::npos) {
      unspoken_.erase(f->block);
      speak(engine_.dropped(f->block));
      publish_grammar_if_changed();
    }
    const std::string mark = f->block + ":speech1:w";
    if (f->kind == "syncPointProgress" && f->id.rfind(mark, 0) == 0) {
      try {
        engine_.progress(f->block, std::stoul(f->id.substr(mark.size())), m.origin);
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
      seen.attention.clear();
      e.kind = u.present ? EventKind::Arrive : EventKind::Leave;
      bool greeted = handle(e);
      // A newcomer she does not speak to at once still gets a glance (thesis 5.3.1).
      if (speaks_ && u.present && !greeted)
        send_own_bml("<gaze id=\"glance\" target=\"user." + u.area + "\" influence=\"HEAD\" relax=\"0.9\" end=\"1.4\"/>");
    }
    // Somebody watching from the background (thesis 5.6): the script may invite her to a free place.
    if (u.observer != seen.observer) {
      seen.observer = u.observer;
      if (u.observer) {
        e.kind = EventKind::Observer;
        handle(e);
      }
    }
    // Unknown attention (no face seen) leaves the last judgement standing.
    if (u.present && !u.attention.empty()) {
      side_talk_attention(u.area, u.attention, m.origin);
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

bool BusAdapter::handle(const InputEvent& e) {
  events_.push_back(e);
  auto outs = engine_.handle(e);
  bool said = std::any_of(outs.begin(), outs.end(), [](const Output& o) { return !o.utterance.text.empty(); });
  speak(std::move(outs));
  publish_grammar_if_changed();
  return said;
}

void BusAdapter::speak(std::vector<Output> outs) {
  if (!speaks_) return;
  const bool visitor_talking = visitor_turn();
  for (Output& out : outs) {
    if (out.bml.priority == BmlPriority::Interrupt) held_.clear();  // replaced before they began
    // In a barge-in pause she is silent already: an interruption (the answer) waits like any line.
    const bool waits = out.bml.priority == BmlPriority::Normal || (listening_ && out.bml.priority == BmlPriority::Interrupt);
    if (visitor_talking && waits && !out.utterance.text.empty()) {
      held_.push_back(std::move(out));
      continue;
    }
    send_bml(out);
  }
}

void BusAdapter::send_bml(const Output& out) {
  if (!out.utterance.text.empty()) unspoken_[out.utterance.bml_id] = out.utterance;
  BmlRequest request = out.bml;
  // The engine's interruption ends what is being said (the XML's REPLACE) and resumes it itself; the
  // realizer's interrupt priority would pause the block and play the rest of it again afterwards.
  if (request.priority == BmlPriority::Interrupt) request.priority = BmlPriority::Normal;
  bus_.publish(make_message(std::move(request), source_, clock_.now(), clock_));
}

void BusAdapter::send_own_bml(const std::string& body) { send_own_bml(body, BmlPriority::Merge, ""); }

void BusAdapter::send_own_bml(const std::string& body, BmlPriority priority, const std::string& attributes) {
  BmlRequest request;
  request.priority = priority;
  request.xml = "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"dialogue" + std::to_string(++own_blocks_) +
                "\" characterId=\"dubravka\" composition=\"MERGE\"" + attributes + ">" + body + "</bml>";
  bus_.publish(make_message(std::move(request), source_, clock_.now(), clock_));
}

bool BusAdapter::visitor_turn() const {
  return std::any_of(talking_.begin(), talking_.end(), [](const auto& t) { return t.second; }) ||
         std::any_of(awaiting_.begin(), awaiting_.end(), [](const auto& a) { return a.second.count > 0; });
}

void BusAdapter::update_hold() {
  const bool now = visitor_turn();
  if (now == timers_held_) return;
  timers_held_ = now;
  engine_.hold_timers(now);
}

void BusAdapter::result_for(const std::string& area) {
  if (auto it = awaiting_.find(area); it != awaiting_.end() && it->second.count > 0) --it->second.count;
  update_hold();
}

void BusAdapter::on_activity(const std::string& area, bool speaking, TimePoint origin) {
  talking_[area] = speaking;
  side_talk_voice(area, speaking, origin);
  if (speaking) voice_since_[area] = origin;
  if (!speaking) {
    Awaited& a = awaiting_[area];
    ++a.count;
    a.since = clock_.now();
  }
  update_hold();
  // Listening: she looks at whoever starts to speak while she is silent.
  if (speaks_ && speaking && agent_speaking_.empty() && (area == "left" || area == "right"))
    send_own_bml("<gazeShift id=\"listen\" target=\"user." + area + "\" influence=\"HEAD\"/>");
}

// The visitor has finished: the lines that waited are said now (the tick after the speech's end, so a
// recognition of that speech, which interrupts, comes first).
void BusAdapter::release_held() {
  if (visitor_turn()) return;
  auto lines = std::move(held_);
  held_.clear();
  for (const Output& out : lines) send_bml(out);
  finish_listening();  // after the answer, which replaces the paused line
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
