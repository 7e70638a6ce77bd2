#include "dubravka/dialogue/engine.hpp"

#include <algorithm>
#include <stdexcept>

#include "bml_builder.hpp"
#include "builtin_variables.hpp"
#include "engine_impl.hpp"
#include "grammar.hpp"

namespace dubravka::dialogue {

namespace {

std::string last_sentence(const std::string& text) {
  // The AIML <that> is the agent's last sentence: split at the last end mark before the final one.
  auto trimmed = squeeze_spaces(text);
  while (!trimmed.empty() && (trimmed.back() == '.' || trimmed.back() == '?' || trimmed.back() == '!')) trimmed.pop_back();
  auto cut = trimmed.find_last_of(".?!");
  return cut == std::string::npos ? trimmed : trimmed.substr(cut + 1);
}

}  // namespace

std::vector<std::size_t> Engine::Impl::speech_of(const std::vector<std::size_t>& scope) const {
  std::vector<std::size_t> out;
  for (auto i : scope) {
    if (script->categories[i].trigger == EventKind::Speech) out.push_back(i);
  }
  return out;
}

Graphmaster Engine::Impl::trie_of(const std::vector<std::size_t>& scope) const {
  Graphmaster g;
  for (auto i : scope) g.add(script->categories[i], i);
  return g;
}

void Engine::Impl::set_state(const std::string& name) {
  state = name;
  vars["GlobalState"] = name;
}

void Engine::Impl::refresh_users() {
  int n = (left_present ? 1 : 0) + (right_present ? 1 : 0);
  vars["UserNumber"] = std::to_string(n);
  vars["UserStatus"] = n == 2 ? "both" : left_present ? "left" : right_present ? "right" : "none";
  vars["FreePlace"] = n != 1 ? "none" : left_present ? "right" : "left";
  bool away = (left_present && left_away) || (right_present && right_away);
  vars["UserAttention"] = away ? "low" : "high";
}

// Updates the variables from the event; false when the event is stale and must be ignored.
bool Engine::Impl::absorb(const InputEvent& e) {
  bool about_one = e.kind == EventKind::Arrive || e.kind == EventKind::Leave || e.kind == EventKind::Attention;
  if (about_one && e.area != "left" && e.area != "right") {
    warnings.push_back("ignored a " + std::string(to_string(e.kind)) + " event for area '" + e.area + "'");
    return false;
  }
  vars["EventArea"] = e.area.empty() ? "none" : e.area;
  switch (e.kind) {
    case EventKind::Arrive:
    case EventKind::Leave: {
      bool here = e.kind == EventKind::Arrive;
      (e.area == "left" ? left_present : right_present) = here;
      (e.area == "left" ? left_away : right_away) = false;
      away_heard.erase(e.area);
      away_deferred.erase(e.area);
      break;
    }
    case EventKind::Attention:
      (e.area == "left" ? left_away : right_away) = e.value == "away";
      if (!reraising) away_heard.erase(e.area);
      if (e.value != "away") away_deferred.erase(e.area);
      break;
    case EventKind::Speech:
      vars["SpeechInput"] = e.text;
      vars["Speaker"] = e.area.empty() ? "none" : e.area;
      break;
    case EventKind::Unrecognized:
      vars["SpeechInput"] = "";
      vars["Speaker"] = e.area.empty() ? "none" : e.area;
      break;
    case EventKind::Collision:
      vars["EventArea"] = "both";
      break;
    case EventKind::Finished: {
      if (queue.empty()) return false;
      // No block named: the first in the queue finished.
      auto it = e.value.empty() ? queue.begin()
                                : std::find_if(queue.begin(), queue.end(), [&](const Spoken& s) { return s.bml_id == e.value; });
      if (it == queue.end()) return false;  // a block that was replaced: it did not really finish
      if (it->dropped) {  // never said: kept to be said, its timers wait for the next line
        keep_unsaid(*it);
        queue.erase(it);
        return queue.empty();
      }
      for (auto done = queue.begin(); done != it + 1; ++done) start_timers_after(done->bml_id, e.time);
      queue.erase(queue.begin(), it + 1);
      if (!queue.empty() && !queue.front().front_since) queue.front().front_since = e.time;
      // Only the end of the last queued block means the agent has stopped talking.
      return queue.empty();
    }
    case EventKind::Timer:
    case EventKind::Observer:
      break;
  }
  refresh_users();
  return true;
}

std::optional<std::string> Engine::Impl::lookup(const std::string& name) const {
  auto it = vars.find(name);
  if (it == vars.end()) return std::nullopt;
  return it->second;
}

void Engine::Impl::assign(const std::string& name, const std::string& value, Position where) {
  auto it = script->variables.find(name);
  if (it != script->variables.end() && !fits_type(it->second.type, value)) {
    warn(where, "'" + value + "' is not a valid value for '" + name + "'; it keeps '" + vars[name] + "'");
    return;
  }
  vars[name] = it == script->variables.end() ? value : canonical_value(it->second.type, value);
  assigned.insert(name);
}

// Understood speech answered by a template that leaves such a variable alone resets it, so a
// count of failures ("pardon?", then "I don't know") starts again after every real answer.
void Engine::Impl::reset_after_speech() {
  for (auto& [name, decl] : script->variables) {
    if (decl.reset_on_speech && !assigned.count(name)) vars[name] = decl.initial;
  }
}

void Engine::Impl::warn(Position where, const std::string& what) {
  warnings.push_back(script->file.string() + ":" + std::to_string(where.line) + ":" + std::to_string(where.column) +
                     ": " + what);
}

// The utterance a timer waited for has ended: its time starts to run now.
void Engine::Impl::start_timers_after(const std::string& bml_id, TimePoint at) {
  for (PendingTimer& t : timers)
    if (t.after_block && *t.after_block == bml_id) {
      t.after_block.reset();
      t.due = at + t.length;
    }
}

// The template that started timers is done: they wait for its utterance `bml_id` to end, or run from
// now when it said nothing. Timers waiting for an utterance that was cut off wait for this one instead.
void Engine::Impl::bind_timers(const std::string& bml_id, const std::vector<std::string>& cut_off) {
  for (PendingTimer& t : timers) {
    if (!t.after_block) continue;
    bool mine = t.after_block->empty() ||
                std::find(cut_off.begin(), cut_off.end(), *t.after_block) != cut_off.end();
    if (!mine) continue;
    if (bml_id.empty()) {
      t.after_block.reset();
      t.due = now + t.length;
    } else {
      t.after_block = bml_id;
    }
  }
}

void Engine::Impl::cancel_timer(const std::string& name) {
  timers.erase(std::remove_if(timers.begin(), timers.end(), [&](const PendingTimer& t) { return t.name == name; }),
               timers.end());
}

void Engine::Impl::run(const InputEvent& e, std::vector<Output>& outs) {
  now = e.time;
  if (!absorb(e)) return;
  vars["Speaking"] = queue.empty() ? "false" : "true";
  if (e.kind == EventKind::Finished && !away_deferred.empty()) {
    hear_deferred_away(e.time, outs);
    if (!queue.empty()) return;  // she asks now: what the end itself leads to (the next stop) waits
  }
  std::optional<Choice> choice;
  confidence.reset();
  if (e.kind == EventKind::Speech) choice = understand(heard_words(e.text));
  else choice = choose_event(e);
  if (!choice) return;
  // A look away while she speaks waits for the end of what she says, unless its template interrupts.
  if (e.kind == EventKind::Attention && e.value == "away" && !queue.empty() &&
      (!choice->chosen->priority || *choice->chosen->priority == BmlPriority::Normal)) {
    away_deferred.insert(e.area);
    return;
  }
  // The answer to a look away is for everyone looking away; a visitor who speaks is with her anyway.
  if (e.kind == EventKind::Attention && e.value == "away") {
    if (left_away) away_heard.insert("left");
    if (right_away) away_heard.insert("right");
  }
  const bool spoken = e.kind == EventKind::Speech || e.kind == EventKind::Unrecognized;  // a visitor spoke to her
  if (spoken) away_heard.insert(e.area);
  answer_ids.clear();
  if (!choice->category->id.empty()) answer_ids.push_back(choice->category->id);
  std::string state_before = state;
  const Template& t = *choice->chosen;
  auto addressee = resolve_addressee(t.addressee, e);
  vars["Addressee"] = addressee;
  Frame frame{choice->category, std::move(choice->captures), 0};
  assigned.clear();
  resumed_text.reset();
  answering = t.addressee.empty() ? &e : nullptr;
  srai_addressee.reset();
  priority_open = !t.priority.has_value();
  srai_priority.reset();
  srai_bml.reset();
  auto text = squeeze_spaces(eval(t.body, frame));
  answering = nullptr;
  priority_open = false;
  if (srai_addressee) addressee = *srai_addressee;  // srai() set Addressee already
  if (e.kind == EventKind::Speech) reset_after_speech();
  if (text.empty() && t.author_bml.empty() && !srai_bml) {  // effects only: nothing is cut off
    bind_timers("", {});
    reraise_attention(e, state_before, outs);
    return;
  }
  auto priority = srai_priority.value_or(t.priority.value_or(default_priority(e, !text.empty())));
  std::vector<std::string> cut_off;
  if (priority == BmlPriority::Interrupt && !queue.empty()) {
    // Keep what was cut off for d:resume, unless an older interruption still waits or the
    // template moved to another state (then it no longer belongs to the conversation).
    // An answer cut off by the next question is not resumed: that question is answered instead.
    const bool superseded = queue.front().reply && spoken;
    std::string rest = superseded || !queue.front().resumable ? std::string() : queue.front().rest(e.time, progress_seen);
    // The lines queued behind it never began: what she meant to say next is said after the resumed part,
    // not lost while their templates' effects (a new state, a question's timers) stay.
    std::string waiting;
    const Spoken* first_waiting = nullptr;
    for (auto s = queue.begin() + 1; s != queue.end(); ++s) {
      if (!s->resumable || (s->reply && spoken)) continue;
      if (!first_waiting) first_waiting = &*s;
      waiting += (waiting.empty() ? "" : " ") + s->text;
    }
    if (interrupted && state == state_before && !waiting.empty()) interrupted->text += " " + waiting;
    // A line marked d:resumable="false" is dropped; an older interruption it cut off still waits.
    if (!interrupted && state == state_before && (!rest.empty() || first_waiting)) {
      interrupted = rest.empty() ? *first_waiting : queue.front();
      interrupted->text = rest.empty() ? waiting : waiting.empty() ? rest : rest + " " + waiting;
      vars["Interrupted"] = "true";
      // A question cut off is asked again, not told on as a story ("As I was saying: ... would you like?").
      const auto kept = squeeze_spaces(interrupted->text);
      vars["InterruptedQuestion"] = !kept.empty() && kept.back() == '?' ? "true" : "false";
      // Never begun (it waited behind a visitor's question): nothing to go back to, "As I was saying" would lie.
      // Without the realizer's reports of when lines begin nothing tells it was not begun.
      vars["InterruptedUnsaid"] = progress_seen && !interrupted->reached_at ? "true" : "false";
    }
    for (const Spoken& s : queue) cut_off.push_back(s.bml_id);
    queue.clear();
  }
  if (!text.empty()) {
    cut_off.insert(cut_off.end(), orphaned.begin(), orphaned.end());
    orphaned.clear();
  }

  Output out;
  out.time = e.time;
  out.trigger = std::string(to_string(e.kind)) + (e.area.empty() ? "" : " " + e.area) +
                (e.kind == EventKind::Timer ? " " + e.value : "");
  out.utterance.text = text;
  out.answer_ids = answer_ids;
  out.confidence = confidence;
  out.utterance.addressee = addressee;
  out.utterance.state = state_before;
  out.utterance.bml_id = "bml" + std::to_string(++bml_count);
  out.bml.priority = priority;
  // A template reached by srai brings its own BML when the chosen one has none.
  const std::string& author_bml = t.author_bml.empty() && srai_bml ? *srai_bml : t.author_bml;
  out.bml.xml = build_bml({out.utterance.bml_id, text, addressee, priority, author_bml, spoken ? e.area : ""});
  if (!text.empty()) {
    const auto front_since = queue.empty() ? std::optional<TimePoint>(e.time) : std::nullopt;
    queue.push_back({out.utterance.bml_id, resumed_text.value_or(text), text, 0, std::nullopt, spoken, t.resumable, front_since, false, std::nullopt});
    bind_timers(out.utterance.bml_id, cut_off);
    last_text = text;
    that = normalise_input(last_sentence(text));
  }
  if (options.bus) {
    options.bus->publish(make_message(out.utterance, "dialogue.info_state", out.time, clock));
    options.bus->publish(make_message(out.bml, "dialogue.info_state", out.time, clock));
  }
  if (text.empty()) bind_timers("", cut_off);
  outs.push_back(std::move(out));
  reraise_attention(e, state_before, outs);
}

// While a visitor speaks the timers stand still: a silence is not counted while someone talks.
void Engine::Impl::hold_timers(bool hold, TimePoint at) {
  if (hold == held_since.has_value()) return;
  if (hold) {
    held_since = at;
    return;
  }
  Duration held = at > *held_since ? at - *held_since : Duration{};
  for (PendingTimer& t : timers)
    if (!t.after_block) t.due += held;
  held_since.reset();
}

void Engine::Impl::fire_timers(TimePoint until, std::vector<Output>& outs) {
  if (held_since) return;
  while (true) {
    auto due = std::min_element(timers.begin(), timers.end(), [](const PendingTimer& a, const PendingTimer& b) {
      if (a.after_block.has_value() != b.after_block.has_value()) return !a.after_block.has_value();
      return a.due != b.due ? a.due < b.due : a.order < b.order;
    });
    if (due != timers.end() && due->after_block) return;  // all waiting for an utterance to end
    if (due == timers.end() || due->due > until) return;
    InputEvent e;
    e.kind = EventKind::Timer;
    e.value = due->name;
    e.time = due->due;
    timers.erase(due);
    run(e, outs);
  }
}

Engine::Engine(std::shared_ptr<const Script> script, Clock& clock, EngineOptions options) {
  if (!script) throw std::invalid_argument("Engine needs a script");
  impl_ = std::make_unique<Impl>(std::move(script), clock, options);
}

Engine::~Engine() = default;

std::vector<Output> Engine::handle(const InputEvent& event) {
  auto outs = poll();
  if (event.kind == EventKind::Speech && !event.alternatives.empty()) {
    InputEvent chosen = event;
    chosen.text = impl_->reading(event);
    impl_->run(chosen, outs);
    return outs;
  }
  impl_->run(event, outs);
  return outs;
}

std::vector<Output> Engine::poll() {
  std::vector<Output> outs;
  impl_->fire_timers(impl_->clock.now(), outs);
  return outs;
}

void Engine::hold_timers(bool hold) { impl_->hold_timers(hold, impl_->clock.now()); }

const std::string& Engine::state() const { return impl_->state; }
const Script& Engine::script() const { return *impl_->script; }
std::optional<std::string> Engine::variable(const std::string& name) const { return impl_->lookup(name); }
const std::map<std::string, std::string>& Engine::variables() const { return impl_->vars; }
const std::vector<std::string>& Engine::warnings() const { return impl_->warnings; }

nlohmann::json Engine::save() const { return save_memory(*impl_, *impl_->script); }

void Engine::restore(const nlohmann::json& saved) {
  EngineMemory& memory = *impl_;
  memory = restore_memory(saved, *impl_->script, memory);
}

Grammar Engine::grammar() const {
  auto topic = impl_->topic_words();
  std::vector<const Category*> live;
  for (const std::string* scope : std::initializer_list<const std::string*>{&impl_->state, &Impl::kGlobal}) {
    auto it = impl_->speech_order.find(*scope);
    if (it == impl_->speech_order.end()) continue;
    for (auto i : it->second) {
      auto& c = impl_->script->categories[i];
      std::vector<std::string> caps;
      const auto& that = impl_->that.empty() ? std::vector<std::string>{"UNDEFINED"} : impl_->that;
      if (match_words(c.that, that, caps) && match_words(c.topic, topic.empty() ? std::vector<std::string>{"UNDEFINED"} : topic, caps)) {
        live.push_back(&c);
      }
    }
  }
  return build_grammar(live);
}

}  // namespace dubravka::dialogue
