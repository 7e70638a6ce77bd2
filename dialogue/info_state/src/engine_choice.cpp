// Choosing what answers an event: the category and template, to whom, at what priority.
#include <algorithm>

#include "builtin_variables.hpp"
#include "engine_impl.hpp"

namespace dubravka::dialogue {

const Template* Engine::Impl::first_valid(const Category& c) const {
  auto look = [this](const std::string& n) { return lookup(n); };
  for (auto& t : c.templates) {
    if (!t.condition || evaluate(*t.condition, look)) return &t;
  }
  return nullptr;
}

std::optional<Choice> Engine::Impl::choose_speech(const std::vector<std::string>& input) const {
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
std::optional<Choice> Engine::Impl::understand(const std::vector<std::string>& input) {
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
std::optional<double> Engine::Impl::understood(const std::vector<std::string>& input) const {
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
std::string Engine::Impl::reading(const InputEvent& e) const {
  if (e.alternatives.empty() || understood(heard_words(e.text))) return e.text;
  const std::string* best = &e.text;
  double surest = -1;
  for (auto& a : e.alternatives)
    if (auto sure = understood(heard_words(a)); sure && *sure > surest) {
      surest = *sure;
      best = &a;
    }
  return *best;
}

std::optional<Choice> Engine::Impl::choose_event(const InputEvent& e) const {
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

std::string Engine::Impl::resolve_addressee(const std::string& wanted, const InputEvent& e) const {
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

BmlPriority Engine::Impl::default_priority(const InputEvent& e, bool has_text) const {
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

}  // namespace dubravka::dialogue
