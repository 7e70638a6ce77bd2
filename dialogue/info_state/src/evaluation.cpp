#include "dubravka/dialogue/evaluation.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "dubravka/core/diagnostic.hpp"
#include "script_model.hpp"
#include "text_util.hpp"

namespace dubravka::dialogue {

std::vector<CorpusQuestion> read_corpus(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(Diagnostic{file, 0, 0, "cannot open the corpus"});
  std::vector<CorpusQuestion> out;
  std::vector<Diagnostic> problems;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (squeeze_spaces(line).empty() || line[0] == '#' || line.rfind("question\t", 0) == 0) continue;
    std::vector<std::string> cols;
    std::stringstream cells(line);
    for (std::string c; std::getline(cells, c, '\t');) cols.push_back(squeeze_spaces(c));
    if (cols.size() != 3) {
      problems.push_back({file, n, 0, "expected 3 tab-separated columns (question, target, split), found " + std::to_string(cols.size())});
    } else if (cols[2] != "author" && cols[2] != "heldout") {
      problems.push_back({file, n, 0, "the split must be 'author' or 'heldout', not '" + cols[2] + "'"});
    } else if (cols[0].empty() || cols[1].empty()) {
      problems.push_back({file, n, 0, "empty question or target"});
    } else {
      out.push_back({cols[0], cols[1], cols[2], n});
    }
  }
  if (!problems.empty()) throw InputError(std::move(problems));
  return out;
}

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::Appropriate: return "appropriate";
    case Verdict::Clarification: return "clarification";
    case Verdict::Wrong: return "wrong";
  }
  return "?";
}

std::optional<HeardText> hear_typed(const std::string& question, const Engine&) { return HeardText(question); }

namespace {

bool has(const std::vector<std::string>& ids, const std::string& id) {
  return std::find(ids.begin(), ids.end(), id) != ids.end();
}

Verdict judge(const std::string& target, const std::vector<std::string>& ids) {
  if (has(ids, target)) return Verdict::Appropriate;
  if (has(ids, kClarifyId)) return Verdict::Clarification;
  return Verdict::Wrong;  // another answer; for an out-of-scope question, answered as a tour topic
}

}  // namespace

Judged ask(const std::shared_ptr<const Script>& script, const CorpusQuestion& q, const Hearing& hear) {
  TimePoint start{};
  VirtualClock clock(start);
  Engine engine(script, clock);
  auto at = [&](double s, EventKind kind, std::string text, std::vector<std::string> alternatives = {}) {
    InputEvent e;
    e.kind = kind;
    e.area = "left";
    e.text = std::move(text);
    e.alternatives = std::move(alternatives);
    e.time = start + from_seconds(s);
    clock.set(e.time);
    return engine.handle(e);
  };
  at(0, EventKind::Arrive, "");
  at(3, EventKind::Speech, "yes");
  Judged j;
  j.question = q;
  const std::optional<HeardText> heard = hear(q.question, engine);
  if (heard) j.heard = heard->text;
  if (!j.heard) {
    auto outs = at(6, EventKind::Unrecognized, "");
    for (auto& o : outs) j.reply += (j.reply.empty() ? "" : " ") + o.utterance.text;
    j.answer_ids = {kClarifyId};
  } else {
    for (auto& o : at(6, EventKind::Speech, *j.heard, heard->alternatives)) {
      j.reply += (j.reply.empty() ? "" : " ") + o.utterance.text;
      j.answer_ids.insert(j.answer_ids.end(), o.answer_ids.begin(), o.answer_ids.end());
      if (o.confidence) j.confidence = o.confidence;
    }
  }
  j.verdict = judge(q.target, j.answer_ids);
  return j;
}

void Rates::add(Verdict v) {
  ++total;
  if (v == Verdict::Appropriate) ++appropriate;
  if (v == Verdict::Clarification) ++clarification;
  if (v == Verdict::Wrong) ++wrong;
}

Rates Evaluation::rates(const std::string& split, bool out_of_scope) const {
  Rates r;
  for (auto& j : judged) {
    if (j.question.split == split && (j.question.target == kDeclineId) == out_of_scope) r.add(j.verdict);
  }
  return r;
}

Evaluation evaluate(const std::shared_ptr<const Script>& script, const std::vector<CorpusQuestion>& corpus,
                    const Hearing& hear) {
  Evaluation e;
  for (auto& q : corpus) e.judged.push_back(ask(script, q, hear));
  return e;
}

}  // namespace dubravka::dialogue

namespace dubravka::dialogue {

Evaluation evaluate_without_own_examples(const std::shared_ptr<const Script>& script,
                                         const std::vector<CorpusQuestion>& corpus, const Hearing& hear) {
  Evaluation e;
  for (auto& q : corpus) {
    const auto words = normalise_input(q.question);
    auto copy = std::make_shared<Script>(*script);
    bool removed = false;
    for (auto& c : copy->categories) {
      auto own = [&](const Category::Example& x) { return normalise_input(x.text) == words; };
      const auto before = c.examples.size();
      std::erase_if(c.examples, own);
      removed = removed || c.examples.size() != before;
    }
    e.judged.push_back(ask(removed ? std::shared_ptr<const Script>(copy) : script, q, hear));
  }
  return e;
}

}  // namespace dubravka::dialogue

namespace dubravka::dialogue {

std::vector<CorpusQuestion> examples_as_corpus(const Script& script) {
  std::vector<CorpusQuestion> out;
  const std::vector<std::string> any = {"*"};
  for (auto& c : script.categories) {
    if (c.id.empty() || c.id == kClarifyId || c.that != any || c.topic != any || (!c.state.empty() && c.state != "Tour"))
      continue;
    for (auto& e : c.examples) out.push_back({e.text, c.id, "author", e.where.line});
  }
  return out;
}

}  // namespace dubravka::dialogue
