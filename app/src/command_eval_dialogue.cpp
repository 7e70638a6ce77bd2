// `dubravka eval-dialogue [--corpus FILE] [--script FILE] [--half author|heldout|both]`: runs the visitor
// questions typed through the real engine, each after the greeting, and prints the appropriate /
// clarification / wrong rates per half; the authoring half's misses are listed for the script's
// author (the held-out half's never are: it only measures).
#include <cstdio>
#include <iostream>

#include "dubravka/app/commands.hpp"
#include "dubravka/core/diagnostic.hpp"
#include "dubravka/dialogue/evaluation.hpp"

namespace dubravka::app {
namespace {

struct EvalArgs {
  std::string corpus = "tests/data/visitor_questions.tsv";
  std::string script = "scripts/dubrovnik.aiml";
  std::string half = "both";
};

void print_rates(const char* half, const char* what, const dialogue::Rates& r, bool out_of_scope) {
  std::printf("%-8s %-13s %4d questions: %s %5.1f %%  clarification %5.1f %%  %s %5.1f %%\n", half, what, r.total,
              out_of_scope ? "declined" : "appropriate", r.share(r.appropriate), r.share(r.clarification),
              out_of_scope ? "answered as a topic" : "wrong", r.share(r.wrong));
}

int run_eval(const EvalArgs& args) {
  auto load = dialogue::load_script(args.script);
  if (!load.usable()) {
    for (const auto& p : load.problems) std::cerr << p.to_string() << "\n";
    std::cerr << "dubravka eval-dialogue: the script has errors (dubravka check " << args.script << ")\n";
    return 2;
  }
  std::vector<dialogue::CorpusQuestion> corpus;
  try {
    corpus = dialogue::read_corpus(args.corpus);
  } catch (const InputError& e) {
    for (auto& d : e.diagnostics()) std::cerr << d.to_string() << "\n";
    return 2;
  }
  std::vector<dialogue::CorpusQuestion> asked;
  for (auto& q : corpus) {
    if (args.half == "both" || q.split == args.half) asked.push_back(q);
  }
  auto eval = dialogue::evaluate(load.script, asked, dialogue::hear_typed);
  for (auto& j : eval.judged) {
    if (j.question.split != "author" || j.verdict == dialogue::Verdict::Appropriate) continue;
    std::string ids;
    for (auto& id : j.answer_ids) ids += (ids.empty() ? "" : ",") + id;
    std::printf("miss %s:%d  %-13s \"%s\" -> %s [%s]%s\n", args.corpus.c_str(), j.question.line,
                dialogue::to_string(j.verdict), j.question.question.c_str(), j.question.target.c_str(),
                ids.empty() ? "no id" : ids.c_str(),
                j.confidence ? (" confidence " + std::to_string(*j.confidence).substr(0, 4)).c_str() : "");
  }
  for (const char* half : {"author", "heldout"}) {
    if (args.half != "both" && args.half != half) continue;
    print_rates(half, "in scope", eval.rates(half, false), false);
    print_rates(half, "out of scope", eval.rates(half, true), true);
  }
  return 0;
}

}  // namespace

void add_eval_dialogue_command(CLI::App& root, int& exit_code) {
  auto args = std::make_shared<EvalArgs>();
  auto* cmd = root.add_subcommand("eval-dialogue", "Measure how a script answers the visitor-question corpus (typed)");
  cmd->add_option("--corpus", args->corpus, "Tab-separated questions, targets and halves")->capture_default_str();
  cmd->add_option("--script", args->script, "The dialogue script")->capture_default_str();
  cmd->add_option("--half", args->half, "Which half to run")->check(CLI::IsMember({"author", "heldout", "both"}))
      ->capture_default_str();
  cmd->callback([args, &exit_code] { exit_code = run_eval(*args); });
}

}  // namespace dubravka::app
