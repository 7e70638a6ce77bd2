#pragma once
// The engine's insides (engine.hpp's Engine::Impl), shared by its sources: engine.cpp (the information
// state, running a template's outcome, timers, the public API), engine_choice.cpp (which category and
// template answer, to whom, at what priority) and engine_template.cpp (evaluating a template's body).
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "dubravka/dialogue/engine.hpp"
#include "engine_memory.hpp"
#include "graphmaster.hpp"
#include "hesitation.hpp"
#include "pattern.hpp"
#include "retrieval.hpp"
#include "script_model.hpp"
#include "text_util.hpp"

namespace dubravka::dialogue {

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

struct Engine::Impl : EngineMemory {
  Impl(std::shared_ptr<const Script> s, Clock& c, EngineOptions o)
      : script(std::move(s)), clock(c), options(o), retriever(*script), hesitations(*script) {
    rng.seed(o.seed);
    for (auto& [name, decl] : script->variables) vars[name] = decl.initial;
    set_state(script->initial_state);
    speech_order[""] = speech_of(script->global_categories);
    for (auto& st : script->states) speech_order[st.name] = speech_of(st.categories);
    tries[""] = trie_of(speech_order[""]);
    for (auto& st : script->states) tries[st.name] = trie_of(speech_order[st.name]);
  }

  // ---- information state (engine.cpp)
  std::vector<std::size_t> speech_of(const std::vector<std::size_t>& scope) const;
  Graphmaster trie_of(const std::vector<std::size_t>& scope) const;
  void set_state(const std::string& name);
  void refresh_users();
  bool absorb(const InputEvent& e);
  void keep_unsaid(const Spoken& s);
  std::optional<std::string> lookup(const std::string& name) const;
  void assign(const std::string& name, const std::string& value, Position where);
  void reset_after_speech();
  void warn(Position where, const std::string& what);
  // ---- timers and output (engine.cpp)
  void start_timers_after(const std::string& bml_id, TimePoint at);
  void bind_timers(const std::string& bml_id, const std::vector<std::string>& cut_off);
  void cancel_timer(const std::string& name);
  void run(const InputEvent& e, std::vector<Output>& outs);
  void hear_deferred_away(TimePoint at, std::vector<Output>& outs);
  void reraise_attention(const InputEvent& cause, const std::string& state_before, std::vector<Output>& outs);
  void hold_timers(bool hold, TimePoint at);
  void fire_timers(TimePoint until, std::vector<Output>& outs);

  // ---- choosing a category (engine_choice.cpp)
  std::vector<std::string> topic_words() const { return normalise_input(vars.at("topic")); }
  const Template* first_valid(const Category& c) const;
  std::optional<Choice> choose_speech(const std::vector<std::string>& input) const;
  std::optional<Choice> understand(const std::vector<std::string>& input);
  // A visitor's words as they are matched: normalised, without hesitations (hesitation.hpp).
  std::vector<std::string> heard_words(const std::string& text) const { return hesitations.clean(normalise_input(text)); }
  std::optional<double> understood(const std::vector<std::string>& input) const;
  std::string reading(const InputEvent& e) const;
  std::optional<Choice> choose_event(const InputEvent& e) const;
  std::string resolve_addressee(const std::string& wanted, const InputEvent& e) const;
  BmlPriority default_priority(const InputEvent& e, bool has_text) const;

  // ---- running a template (engine_template.cpp)
  std::string eval(const std::vector<Node>& nodes, Frame& f);
  static std::string capture(const std::vector<std::string>& caps, int index);
  bool branch_holds(const Branch& b, const std::string& default_name) const;
  std::string srai(const std::string& text, Frame& f, Position where);
  std::string eval(const Node& n, Frame& f);

  static inline const std::string kGlobal;  // speech_order's key for the GlobalState categories

  std::shared_ptr<const Script> script;
  Clock& clock;
  EngineOptions options;
  std::map<std::string, std::vector<std::size_t>> speech_order;  // speech categories per scope, file order
  std::map<std::string, Graphmaster> tries;
  std::optional<std::string> resumed_text;  // set by d:resume in the running template
  // The addressee a category reached by srai asks for (its d:to): the reply is that category's, so
  // it goes where that one says, unless the template that forwarded names its own.
  const InputEvent* answering = nullptr;
  std::optional<std::string> srai_addressee;
  // Its d:priority likewise, unless the forwarding template sets one (`priority_open` is false then).
  bool priority_open = false;
  std::optional<BmlPriority> srai_priority;
  std::optional<std::string> srai_bml;  // d:bml of the first template reached by srai that has one
  std::set<std::string> assigned;     // variables the running template set
  std::vector<std::string> orphaned;  // dropped lines whose timers wait for the next line's end
  bool progress_seen = false;  // the realizer reports when lines begin (not so in an events file)
  bool reraising = false;               // running an attention event again for a new state
  std::vector<std::string> warnings;
  Retriever retriever;
  Hesitations hesitations;  // taken out of what a visitor said before it is matched
  std::vector<std::string> answer_ids;  // of the running template's categories
  std::optional<double> confidence;     // of the last retrieval
};

}  // namespace dubravka::dialogue
