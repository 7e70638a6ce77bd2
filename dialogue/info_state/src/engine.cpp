#include "dubravka/dialogue/engine.hpp"

#include <algorithm>
#include <deque>
#include <random>
#include <set>
#include <stdexcept>

#include "bml_builder.hpp"
#include "engine_memory.hpp"
#include "builtin_variables.hpp"
#include "grammar.hpp"
#include "graphmaster.hpp"
#include "pattern.hpp"
#include "retrieval.hpp"
#include "script_model.hpp"
#include "text_util.hpp"

namespace dubravka::dialogue {

namespace {

// What one category's template needs while it runs.
struct Frame {
  const Category* category = nullptr;
  Captures captures;
  int depth = 0;
};

struct Choice {
  const Category* category = nullptr;
  const Template* chosen = nullptr;
  Captures captures;
};

std::string last_sentence(const std::string& text) {
  // The AIML <that> is the agent's last sentence: split at the last end mark before the final one.
  auto trimmed = squeeze_spaces(text);
  while (!trimmed.empty() && (trimmed.back() == '.' || trimmed.back() == '?' || trimmed.back() == '!')) trimmed.pop_back();
  auto cut = trimmed.find_last_of(".?!");
  return cut == std::string::npos ? trimmed : trimmed.substr(cut + 1);
}

}  // namespace

struct Engine::Impl : EngineMemory {
  Impl(std::shared_ptr<const Script> s, Clock& c, EngineOptions o)
      : script(std::move(s)), clock(c), options(o), retriever(*script) {
    rng.seed(o.seed);
    for (auto& [name, decl] : script->variables) vars[name] = decl.initial;
    set_state(script->initial_state);
    speech_order[""] = speech_of(script->global_categories);
    for (auto& st : script->states) speech_order[st.name] = speech_of(st.categories);
    tries[""] = trie_of(speech_order[""]);
    for (auto& st : script->states) tries[st.name] = trie_of(speech_order[st.name]);
  }

  std::vector<std::size_t> speech_of(const std::vector<std::size_t>& scope) const {
    std::vector<std::size_t> out;
    for (auto i : scope) {
      if (script->categories[i].trigger == EventKind::Speech) out.push_back(i);
    }
    return out;
  }

  Graphmaster trie_of(const std::vector<std::size_t>& scope) const {
    Graphmaster g;
    for (auto i : scope) g.add(script->categories[i], i);
    return g;
  }

  // ---- information state ------------------------------------------------------------------

  void set_state(const std::string& name) {
    state = name;
    vars["GlobalState"] = name;
  }

  void refresh_users() {
    int n = (left_present ? 1 : 0) + (right_present ? 1 : 0);
    vars["UserNumber"] = std::to_string(n);
    vars["UserStatus"] = n == 2 ? "both" : left_present ? "left" : right_present ? "right" : "none";
    vars["FreePlace"] = n != 1 ? "none" : left_present ? "right" : "left";
    bool away = (left_present && left_away) || (right_present && right_away);
    vars["UserAttention"] = away ? "low" : "high";
  }

  // Updates the variables from the event; false when the event is stale and must be ignored.
  bool absorb(const InputEvent& e) {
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
        break;
      }
      case EventKind::Attention:
        (e.area == "left" ? left_away : right_away) = e.value == "away";
        if (!reraising) away_heard.erase(e.area);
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
        if (e.value.empty()) {
          start_timers_after(queue.front().bml_id, e.time);
          queue.pop_front();
          return queue.empty();
        }
        auto it = std::find_if(queue.begin(), queue.end(), [&](const Spoken& s) { return s.bml_id == e.value; });
        if (it == queue.end()) return false;  // a block that was replaced: it did not really finish
        for (auto done = queue.begin(); done != it + 1; ++done) start_timers_after(done->bml_id, e.time);
        queue.erase(queue.begin(), it + 1);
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

  std::optional<std::string> lookup(const std::string& name) const {
    auto it = vars.find(name);
    if (it == vars.end()) return std::nullopt;
    return it->second;
  }

  void assign(const std::string& name, const std::string& value, Position where) {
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
  void reset_after_speech() {
    for (auto& [name, decl] : script->variables) {
      if (decl.reset_on_speech && !assigned.count(name)) vars[name] = decl.initial;
    }
  }

  void warn(Position where, const std::string& what) {
    warnings.push_back(script->file.string() + ":" + std::to_string(where.line) + ":" + std::to_string(where.column) +
                       ": " + what);
  }

  // ---- choosing a category ------------------------------------------------------------------

  const Template* first_valid(const Category& c) const {
    auto look = [this](const std::string& n) { return lookup(n); };
    for (auto& t : c.templates) {
      if (!t.condition || evaluate(*t.condition, look)) return &t;
    }
    return nullptr;
  }

  std::vector<std::string> topic_words() const { return normalise_input(vars.at("topic")); }

  std::optional<Choice> choose_speech(const std::vector<std::string>& input) const {
    auto topic = topic_words();
    for (const std::string* scope : {&state, &kGlobal}) {
      auto it = tries.find(*scope);
      if (it == tries.end()) continue;
      Choice c;
      bool found = it->second.search(input, that, topic, [&](std::size_t i, const Captures& caps) {
        c.chosen = first_valid(script->categories[i]);
        if (!c.chosen) return false;
        c.category = &script->categories[i];
        c.captures = caps;
        return true;
      });
      if (found) return c;
    }
    return std::nullopt;
  }

  // Robust matching: when only a broad pattern matched, a confident retrieval answers instead.
  std::optional<Choice> understand(const std::vector<std::string>& input) {
    auto choice = choose_speech(input);
    if (!choice) return choice;
    auto routing = retriever.reroute(static_cast<std::size_t>(choice->category - script->categories.data()), input,
                                     state, that, topic_words());
    if (routing.confidence) confidence = routing.confidence;
    if (!routing.category) return choice;
    auto& c = script->categories[*routing.category];
    if (auto* t = first_valid(c)) return Choice{&c, t, {}};
    return choice;
  }

  // How surely the engine would answer these words with a category of its own: for a pattern that is
  // not broad, the share of the words it holds; the retrieval's confidence when it places a broad match, nothing when only a broad
  // pattern or a request to say it again answers. Changes nothing (unlike understand).
  std::optional<double> understood(const std::vector<std::string>& input) const {
    auto choice = choose_speech(input);
    if (!choice) return std::nullopt;
    auto routing = retriever.reroute(static_cast<std::size_t>(choice->category - script->categories.data()), input,
                                     state, that, topic_words());
    if (routing.confidence && !routing.category) return std::nullopt;
    const Category& c = routing.category ? script->categories[*routing.category] : *choice->category;
    if (c.id == "clarify" || retriever.is_broad(c)) return std::nullopt;
    if (routing.confidence) return routing.confidence;
    // A pattern: as sure as the share of the words its fixed words matched ("pardon walls really hi"
    // holds little of PARDON *).
    std::size_t loose = 0;
    for (auto& star : choice->captures.stars) loose += split_words(star).size();
    return input.empty() ? 0.0 : 1.0 - static_cast<double>(std::min(loose, input.size())) / static_cast<double>(input.size());
  }

  // The recognizer's reading of an utterance when the engine understands it; else the alternative it
  // understands most surely (the first of equals: they come best first).
  std::string reading(const InputEvent& e) const {
    if (e.alternatives.empty() || understood(normalise_input(e.text))) return e.text;
    const std::string* best = &e.text;
    double surest = -1;
    for (auto& a : e.alternatives)
      if (auto sure = understood(normalise_input(a)); sure && *sure > surest) {
        surest = *sure;
        best = &a;
      }
    return *best;
  }

  std::optional<Choice> choose_event(const InputEvent& e) const {
    const std::vector<std::size_t>* scopes[2] = {nullptr, &script->global_categories};
    if (auto* st = script->find_state(state)) scopes[0] = &st->categories;
    for (auto* scope : scopes) {
      if (!scope) continue;
      for (auto i : *scope) {
        auto& cat = script->categories[i];
        if (cat.trigger != e.kind) continue;
        if (!cat.event_value.empty() && cat.event_value != e.value) continue;
        if (auto* t = first_valid(cat)) return Choice{&cat, t, {}};
      }
    }
    return std::nullopt;
  }

  // ---- running a template ---------------------------------------------------------------------

  std::string eval(const std::vector<Node>& nodes, Frame& f) {
    std::string out;
    for (auto& n : nodes) out += eval(n, f);
    return out;
  }

  static std::string capture(const std::vector<std::string>& caps, int index) {
    auto i = static_cast<std::size_t>(index - 1);
    return i < caps.size() ? to_lower(caps[i]) : "";
  }

  bool branch_holds(const Branch& b, const std::string& default_name) const {
    if (b.test && !evaluate(*b.test, [this](const std::string& n) { return lookup(n); })) return false;
    if (!b.value) return true;
    auto value = lookup(b.name ? *b.name : default_name).value_or("");
    auto words = normalise_input(value);
    if (*b.value == "*") return !words.empty();
    std::vector<std::string> caps;
    return match_words(split_words(*b.value), words, caps);
  }

  std::string srai(const std::string& text, Frame& f, Position where) {
    if (f.depth >= options.srai_depth_limit) {
      warn(where, "srai nested deeper than " + std::to_string(options.srai_depth_limit) + " levels; stopped");
      return "";
    }
    auto choice = understand(normalise_input(text));
    if (!choice) return "";
    if (!choice->category->id.empty()) answer_ids.push_back(choice->category->id);
    Frame inner{choice->category, std::move(choice->captures), f.depth + 1};
    return eval(choice->chosen->body, inner);
  }

  std::string eval(const Node& n, Frame& f) {
    switch (n.kind) {
      case NodeKind::Text: return n.text;
      case NodeKind::Star: return capture(f.captures.stars, n.index);
      case NodeKind::ThatStar: return capture(f.captures.thatstars, n.index);
      case NodeKind::TopicStar: return capture(f.captures.topicstars, n.index);
      case NodeKind::Srai: return srai(eval(n.children, f), f, n.where);
      case NodeKind::Sr: return srai(capture(f.captures.stars, 1), f, n.where);
      case NodeKind::Set: {
        auto value = squeeze_spaces(eval(n.children, f));
        assign(n.text, value, n.where);
        return lookup(n.text).value_or("");
      }
      case NodeKind::Get: return lookup(n.text).value_or("");
      case NodeKind::Think: eval(n.children, f); return "";
      case NodeKind::Uppercase: return to_upper(eval(n.children, f));
      case NodeKind::Lowercase: return to_lower(eval(n.children, f));
      case NodeKind::Bot: {
        auto it = script->bot.find(n.text);
        return it == script->bot.end() ? "" : it->second;
      }
      case NodeKind::Condition:
        for (auto& b : n.branches) {
          if (branch_holds(b, n.condition_name)) return eval(b.body, f);
        }
        return "";
      case NodeKind::Random: {
        if (n.branches.empty()) return "";
        auto pick = static_cast<std::size_t>(rng() % n.branches.size());
        return eval(n.branches[pick].body, f);
      }
      case NodeKind::Effect: {
        if (n.has_add) {
          long sum = 0;
          if (__builtin_add_overflow(std::stol(vars[n.text]), n.add, &sum)) {
            warn(n.where, "'" + n.text + "' would overflow; it keeps " + vars[n.text]);
          } else {
            assign(n.text, std::to_string(sum), n.where);
          }
        } else {
          assign(n.text, n.children.empty() ? n.value : squeeze_spaces(eval(n.children, f)), n.where);
        }
        return "";
      }
      case NodeKind::Goto:
        // What was cut off belonged to the state left behind: it is not resumed in the new one.
        if (n.text != state) {
          interrupted.reset();
          vars["Interrupted"] = "false";
        }
        set_state(n.text);
        return "";
      case NodeKind::StartTimer: {
        cancel_timer(n.text);
        PendingTimer timer{n.text, now + from_seconds(n.seconds), timer_order++, std::nullopt, from_seconds(n.seconds)};
        if (options.timers_after_speech) timer.after_block = std::string();
        timers.push_back(std::move(timer));
        return "";
      }
      case NodeKind::CancelTimer: cancel_timer(n.text); return "";
      case NodeKind::Repeat: return " " + last_text + " ";
      case NodeKind::Resume: {
        if (!interrupted) return "";
        auto text = interrupted->text;
        resumed_text = text;  // so "As I was saying" does not pile up if this is interrupted too
        interrupted.reset();
        vars["Interrupted"] = "false";
        return " " + text + " ";
      }
    }
    return "";
  }

  // The utterance a timer waited for has ended: its time starts to run now.
  void start_timers_after(const std::string& bml_id, TimePoint at) {
    for (PendingTimer& t : timers)
      if (t.after_block && *t.after_block == bml_id) {
        t.after_block.reset();
        t.due = at + t.length;
      }
  }
  // The template that started timers is done: they wait for its utterance `bml_id` to end, or run from
  // now when it said nothing. Timers waiting for an utterance that was cut off wait for this one instead.
  void bind_timers(const std::string& bml_id, const std::vector<std::string>& cut_off) {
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

  void cancel_timer(const std::string& name) {
    timers.erase(std::remove_if(timers.begin(), timers.end(), [&](const PendingTimer& t) { return t.name == name; }),
                 timers.end());
  }

  // ---- output -----------------------------------------------------------------------------------

  std::string resolve_addressee(const std::string& wanted, const InputEvent& e) const {
    auto present = [&]() -> std::string {
      if (left_present != right_present) return left_present ? "left" : "right";
      return "both";
    };
    auto area_or_present = [&](const std::string& a) { return (a == "left" || a == "right") ? a : present(); };
    std::string w = wanted;
    if (w.empty()) {
      bool spoken = e.kind == EventKind::Speech || e.kind == EventKind::Unrecognized;
      bool about_one = e.kind == EventKind::Arrive || e.kind == EventKind::Leave || e.kind == EventKind::Attention;
      w = spoken ? "speaker" : about_one ? "event" : "present";
    }
    if (w == "left" || w == "right" || w == "both") return w;
    if (w == "speaker") return area_or_present(vars.at("Speaker"));
    if (w == "event") return area_or_present(e.area);
    if (w == "other") {
      auto s = vars.at("Speaker");
      std::string other = s == "left" ? "right" : s == "right" ? "left" : "";
      bool there = other == "left" ? left_present : other == "right" ? right_present : false;
      return there ? other : present();
    }
    return present();
  }

  BmlPriority default_priority(const InputEvent& e, bool has_text) const {
    if (!has_text) return BmlPriority::Merge;  // gestures only: alongside whatever is going on
    if (queue.empty()) return BmlPriority::Normal;
    switch (e.kind) {
      case EventKind::Speech:
      case EventKind::Unrecognized:
      case EventKind::Collision:
      case EventKind::Arrive:
      case EventKind::Leave:
        return BmlPriority::Interrupt;  // someone needs an answer now
      default:
        return BmlPriority::Normal;  // e.g. low attention: finish the sentence, then ask (thesis 5.3.1)
    }
  }

  void run(const InputEvent& e, std::vector<Output>& outs) {
    now = e.time;
    if (!absorb(e)) return;
    std::optional<Choice> choice;
    confidence.reset();
    if (e.kind == EventKind::Speech) choice = understand(normalise_input(e.text));
    else choice = choose_event(e);
    if (!choice) return;
    // The answer to a look away is for everyone looking away; a visitor who speaks is with her anyway.
    if (e.kind == EventKind::Attention && e.value == "away") {
      if (left_away) away_heard.insert("left");
      if (right_away) away_heard.insert("right");
    }
    if (e.kind == EventKind::Speech || e.kind == EventKind::Unrecognized) away_heard.insert(e.area);
    answer_ids.clear();
    if (!choice->category->id.empty()) answer_ids.push_back(choice->category->id);
    std::string state_before = state;
    const Template& t = *choice->chosen;
    auto addressee = resolve_addressee(t.addressee, e);
    vars["Addressee"] = addressee;
    Frame frame{choice->category, std::move(choice->captures), 0};
    assigned.clear();
    resumed_text.reset();
    auto text = squeeze_spaces(eval(t.body, frame));
    if (e.kind == EventKind::Speech) reset_after_speech();
    if (text.empty() && t.author_bml.empty()) {  // effects only: nothing is cut off
      bind_timers("", {});
      reraise_attention(e, state_before, outs);
      return;
    }
    auto priority = t.priority.value_or(default_priority(e, !text.empty()));
    std::vector<std::string> cut_off;
    if (priority == BmlPriority::Interrupt && !queue.empty()) {
      // Keep what was cut off for d:resume, unless an older interruption still waits or the
      // template moved to another state (then it no longer belongs to the conversation).
      // An answer cut off by the next question is not resumed: that question is answered instead.
      const bool superseded = queue.front().reply && (e.kind == EventKind::Speech || e.kind == EventKind::Unrecognized);
      std::string rest = queue.front().rest(e.time);
      if (!interrupted && state == state_before && !superseded && !rest.empty()) {
        interrupted = queue.front();
        interrupted->text = std::move(rest);
        vars["Interrupted"] = "true";
      }
      for (const Spoken& s : queue) cut_off.push_back(s.bml_id);
      queue.clear();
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
    out.bml.xml = build_bml({out.utterance.bml_id, text, addressee, priority, t.author_bml});
    if (!text.empty()) {
      const bool reply = e.kind == EventKind::Speech || e.kind == EventKind::Unrecognized;
      queue.push_back({out.utterance.bml_id, resumed_text.value_or(text), text, 0, std::nullopt, reply});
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

  // A visitor who looked away while no state had an answer for it is still away when the conversation
  // reaches a new state: that state hears it as if it happened now (its "not interested" question),
  // once per look away.
  void reraise_attention(const InputEvent& cause, const std::string& state_before, std::vector<Output>& outs) {
    if (state == state_before || reraising) return;
    for (const char* area : {"left", "right"}) {
      const bool here = area == std::string_view("left") ? left_present && left_away : right_present && right_away;
      if (!here || away_heard.count(area)) continue;
      InputEvent again;
      again.kind = EventKind::Attention;
      again.area = area;
      again.value = "away";
      again.time = cause.time;
      reraising = true;
      run(again, outs);
      reraising = false;
      return;
    }
  }

  // While a visitor speaks the timers stand still: a silence is not counted while someone talks.
  void hold_timers(bool hold, TimePoint at) {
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

  void fire_timers(TimePoint until, std::vector<Output>& outs) {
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

  static inline const std::string kGlobal;  // speech_order's key for the GlobalState categories

  std::shared_ptr<const Script> script;
  Clock& clock;
  EngineOptions options;
  std::map<std::string, std::vector<std::size_t>> speech_order;  // speech categories per scope, file order
  std::map<std::string, Graphmaster> tries;
  std::optional<std::string> resumed_text;  // set by d:resume in the running template
  std::set<std::string> assigned;     // variables the running template set
  bool reraising = false;               // running an attention event again for a new state
  std::vector<std::string> warnings;
  Retriever retriever;
  std::vector<std::string> answer_ids;  // of the running template's categories
  std::optional<double> confidence;     // of the last retrieval
};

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

void Engine::progress(const std::string& bml_id, std::size_t word_index) {
  for (Spoken& s : impl_->queue)
    if (s.bml_id == bml_id) s.reached = std::max(s.reached, word_index);
}

void Engine::progress(const std::string& bml_id, std::size_t word_index, TimePoint at) {
  for (Spoken& s : impl_->queue)
    if (s.bml_id == bml_id && (word_index > s.reached || !s.reached_at)) {
      s.reached = std::max(s.reached, word_index);
      // Only a sentence's start times it (a beat's mark inside a sentence is not where it began).
      const auto words = split_words(s.full_text);
      const bool starts = word_index == 0 || (word_index < words.size() && !words[word_index - 1].empty() &&
                                              std::string_view(".?!").find(words[word_index - 1].back()) != std::string_view::npos);
      if (starts) s.reached_at = at;
    }
}

void Engine::hold_timers(bool hold) { impl_->hold_timers(hold, impl_->clock.now()); }

const std::string& Engine::state() const { return impl_->state; }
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
