// `dubravka check` for <d:example>: each example is routed as the engine would route it (the
// Graphmaster in the category's state, then retrieval when only a broad pattern matches), and a
// warning names the category it would reach when that is not the category it belongs to.
#include <cstdio>
#include <map>

#include "graphmaster.hpp"
#include "retrieval.hpp"
#include "text_util.hpp"

namespace dubravka::dialogue {
namespace {

std::string describe(const Category& c) {
  std::string what = c.id.empty() ? "the category" : "'" + c.id + "'";
  return what + " at line " + std::to_string(c.where.line);
}

}  // namespace

void check_examples(const Script& script, std::vector<ScriptProblem>& problems) {
  Retriever retriever(script);
  std::map<std::string, Graphmaster> tries;  // "" = GlobalState
  for (std::size_t i = 0; i < script.categories.size(); ++i) {
    auto& c = script.categories[i];
    if (c.trigger == EventKind::Speech) tries[c.state].add(c, i);
  }
  for (std::size_t i = 0; i < script.categories.size(); ++i) {
    auto& c = script.categories[i];
    std::vector<std::string> that = c.that == std::vector<std::string>{"*"} ? std::vector<std::string>{} : c.that;
    std::vector<std::string> topic = c.topic == std::vector<std::string>{"*"} ? std::vector<std::string>{} : c.topic;
    auto own = retriever.destination(i);
    for (auto& e : c.examples) {
      auto words = normalise_input(e.text);
      std::optional<std::size_t> matched;
      for (const std::string& scope : {c.state, std::string()}) {
        auto it = tries.find(scope);
        if (matched || it == tries.end()) continue;
        it->second.search(words, that, topic, [&](std::size_t m, const Captures&) {
          matched = m;
          return true;
        });
      }
      std::optional<std::size_t> routed;
      std::string why = "no category fits it";
      if (matched) {
        auto r = retriever.reroute(*matched, words, c.state, that, topic);
        char conf[32];
        std::snprintf(conf, sizeof conf, "%.2f", r.confidence.value_or(0));
        if (!r.confidence) {
          routed = retriever.destination(*matched);
          why = "its pattern at line " + std::to_string(script.categories[*matched].where.line) + " matches";
        } else if (r.category && r.confidence >= script.match_threshold) {
          routed = retriever.destination(*r.category);
          why = std::string("retrieval, confidence ") + conf;
        } else if (r.category || !script.categories[*matched].fallback) {
          why = std::string("retrieval is not confident enough (") + conf + " below the threshold), so it asks again";
        } else {
          routed = retriever.destination(*matched);
          why = "the broad pattern at line " + std::to_string(script.categories[*matched].where.line) +
                " matches and retrieval is not confident (" + conf + ")";
        }
      }
      auto& target = script.categories[own];
      bool same = routed && (*routed == own || (!target.id.empty() && script.categories[*routed].id == target.id));
      if (same) continue;
      std::string reason = "the example \"" + e.text + "\" would not reach " + describe(target) + ": ";
      reason += routed ? "the engine answers it with " + describe(script.categories[*routed]) + " (" + why + ")" : why;
      problems.push_back({Severity::Warning, Diagnostic{script.file, e.where.line, e.where.column, reason}});
    }
  }
}

}  // namespace dubravka::dialogue
