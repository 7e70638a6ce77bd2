#include "grammar.hpp"

#include <set>

#include "pattern.hpp"
#include "text_util.hpp"

namespace dubravka::dialogue {

Grammar build_grammar(const std::vector<const Category*>& categories) {
  std::set<std::string> words;
  std::set<std::string> alternatives;  // a set: the same pattern in two states is listed once
  for (auto* c : categories) {
    if (c->internal) continue;  // said by the script to itself (srai), never by a visitor
    std::string alt;
    for (auto& token : c->pattern) {
      if (!alt.empty()) alt += ' ';
      if (is_wildcard(token)) {
        alt += "<word>+";
      } else {
        words.insert(to_lower(token));
        alt += to_lower(token);
      }
    }
    if (!alt.empty()) alternatives.insert(alt);
  }
  Grammar g;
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

}  // namespace dubravka::dialogue
