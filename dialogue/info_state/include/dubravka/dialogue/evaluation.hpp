#pragma once
// Measuring how well a script understands visitors (issue 18): each corpus question is asked in a
// fresh conversation after the greeting, and the reply is judged by the d:id of the categories that
// answered. The "hearing" step turns a question into what the engine gets: typed, the question itself;
// a spoken mode can synthesize and recognize it instead without changing the rest.
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dubravka/dialogue/engine.hpp"

namespace dubravka::dialogue {

struct CorpusQuestion {
  std::string question;
  std::string target;  // a category's d:id, or "decline" for an out-of-scope question
  std::string split;   // "author" or "heldout"
  int line = 0;
};

// Reads the tab-separated corpus (question, target, split; '#' comments and the header skipped).
// Throws InputError naming the file, line and reason of every bad line.
std::vector<CorpusQuestion> read_corpus(const std::filesystem::path& file);

inline constexpr const char* kDeclineId = "decline";
inline constexpr const char* kClarifyId = "clarify";

// In scope: Appropriate = the target answered. Out of scope: Appropriate = declined.
// Clarification = the script asked again or offered its topics. Wrong = any other answer.
enum class Verdict { Appropriate, Clarification, Wrong };
const char* to_string(Verdict v);

// What the engine gets for a question: the words, and the recognizer's other readings (spoken).
struct HeardText {
  HeardText(std::string words = {}, std::vector<std::string> others = {}) : text(std::move(words)), alternatives(std::move(others)) {}
  std::string text;
  std::vector<std::string> alternatives;
};
// What the engine gets for a question in the current conversation (the engine's state at hand).
using Hearing = std::function<std::optional<HeardText>(const std::string& question, const Engine& engine)>;
std::optional<HeardText> hear_typed(const std::string& question, const Engine& engine);

struct Judged {
  CorpusQuestion question;
  std::optional<std::string> heard;  // nullopt: nothing was recognized
  std::string reply;
  std::vector<std::string> answer_ids;
  std::optional<double> confidence;
  Verdict verdict = Verdict::Wrong;
};

// Asks one question after the greeting: a visitor arrives on the left and answers "yes".
Judged ask(const std::shared_ptr<const Script>& script, const CorpusQuestion& q, const Hearing& hear = hear_typed);

struct Rates {
  int total = 0, appropriate = 0, clarification = 0, wrong = 0;
  void add(Verdict v);
  double share(int n) const { return total ? 100.0 * n / total : 0; }
};

struct Evaluation {
  std::vector<Judged> judged;
  // Per half ("author", "heldout"): in-scope questions and out-of-scope ones apart.
  Rates rates(const std::string& split, bool out_of_scope) const;
};

Evaluation evaluate(const std::shared_ptr<const Script>& script, const std::vector<CorpusQuestion>& corpus,
                    const Hearing& hear = hear_typed);

// The same, each question asked of a copy of the script without the d:example questions that are
// that question (as normalised input): half the authoring questions are examples word for word, so
// the plain figure says how well the script remembers them, this one how well it generalizes (a
// tuning figure for the authoring half that needs no look at the held-out half).
Evaluation evaluate_without_own_examples(const std::shared_ptr<const Script>& script,
                                         const std::vector<CorpusQuestion>& corpus, const Hearing& hear = hear_typed);

// The script's own d:example questions as an authoring corpus (target: the category's d:id, split
// "author", line: the example's), for the GlobalState's and the Tour state's categories that need no
// <that> or <topic>: asked without their own examples, a second tuning set that holds no corpus
// question the script was not written from.
std::vector<CorpusQuestion> examples_as_corpus(const Script& script);

}  // namespace dubravka::dialogue
