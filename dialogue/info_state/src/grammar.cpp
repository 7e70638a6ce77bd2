#include "grammar.hpp"

#include <set>
#include <stdexcept>

#include "dubravka/dialogue/state_grammar.hpp"

#include "pattern.hpp"
#include "text_util.hpp"

namespace dubravka::dialogue {

Grammar build_grammar(const std::vector<const Category*>& categories) {
  std::set<std::string> words;
  std::set<std::string> alternatives;  // a set: the same pattern in two states is listed once
  std::set<std::string> sentences;     // the patterns again, "*" for a wildcard, for a language model
  std::set<std::string> examples;      // the categories' d:example questions, normalised, lower case
  bool wildcards = false;
  for (auto* c : categories) {
    // Example questions are what visitors say (even to a category reached by srai only): the
    // language model learns their phrasings, which the patterns alone do not have.
    for (auto& e : c->examples) {
      std::string sentence = to_lower(join_words(normalise_input(e.text)));
      if (!sentence.empty()) examples.insert(std::move(sentence));
    }
    if (c->internal) continue;  // said by the script to itself (srai), never by a visitor
    std::string alt, sentence;
    for (auto& token : c->pattern) {
      if (!alt.empty()) alt += ' ', sentence += ' ';
      if (is_wildcard(token)) {
        alt += "<word>+";
        sentence += '*';
        wildcards = true;
      } else {
        words.insert(to_lower(token));
        alt += to_lower(token);
        sentence += to_lower(token);
      }
    }
    if (!alt.empty()) alternatives.insert(alt);
    if (!sentence.empty() && sentence != "*") sentences.insert(sentence);
  }
  Grammar g;
  // Only where a wildcard can hold ordinary English does the recognizer need a language model;
  // closed answers (yes/no, names) keep their grammar alone.
  if (wildcards) {
    sentences.insert(examples.begin(), examples.end());
    g.sentences.assign(sentences.begin(), sentences.end());
  }
  g.keywords.assign(words.begin(), words.end());
  g.jsgf = "#JSGF V1.0;\ngrammar dubravka;\n";
  // A wildcard stands for any of the script's own words: the recognizer cannot listen for more.
  g.jsgf += "<word> = ";
  if (words.empty()) g.jsgf += "<VOID>";
  bool first = true;
  for (auto& w : words) {
    g.jsgf += (first ? "" : " | ") + w;
    first = false;
  }
  g.jsgf += ";\npublic <request> = ";
  if (alternatives.empty()) g.jsgf += "<VOID>";
  first = true;
  for (auto& a : alternatives) {
    g.jsgf += (first ? "" : " | ") + a;
    first = false;
  }
  g.jsgf += ";\n";
  return g;
}

std::vector<std::string> state_names(const Script& script) {
  std::vector<std::string> names;
  for (auto& st : script.states) names.push_back(st.name);
  return names;
}

Grammar state_grammar(const Script& script, const std::string& state) {
  const StateDecl* decl = script.find_state(state);
  if (!decl) {
    std::string names;
    for (auto& n : state_names(script)) names += (names.empty() ? "" : ", ") + n;
    throw std::invalid_argument(script.file.string() + ": no state '" + state + "' (the states are " + names + ")");
  }
  // As the engine does on entering the state: its categories and the global ones whose <that> and
  // <topic> hold with nothing said yet.
  const std::vector<std::string> undefined{"UNDEFINED"};
  std::vector<const Category*> live;
  for (const auto* list : {&decl->categories, &script.global_categories}) {
    for (auto i : *list) {
      auto& c = script.categories[i];
      std::vector<std::string> caps;
      if (c.trigger == EventKind::Speech && match_words(c.that, undefined, caps) && match_words(c.topic, undefined, caps))
        live.push_back(&c);
    }
  }
  return build_grammar(live);
}

}  // namespace dubravka::dialogue
