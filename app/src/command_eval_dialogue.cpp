// `dubravka eval-dialogue [--corpus FILE] [--script FILE] [--half author|heldout|both] [--spoken]`: runs the
// visitor questions through the real engine, each after the greeting, and prints the appropriate /
// clarification / wrong rates per half; the authoring half's misses are listed for the script's
// author (the held-out half's never are: it only measures). Typed, the engine gets the question;
// spoken, each question is said by each espeak-ng voice and heard by the kiosk's recognition for the
// state the conversation is in (kiosk::StateHearing), and the engine gets what was recognized.
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <iostream>
#include <map>
#include <sstream>

#include "asr_option.hpp"
#include "dubravka/app/commands.hpp"
#include "dubravka/core/diagnostic.hpp"
#include "dubravka/dialogue/evaluation.hpp"
#include "dubravka/dialogue/state_grammar.hpp"
#include "dubravka/asr/recognizer.hpp"
#include "dubravka/kiosk/state_recognition.hpp"
#include "dubravka/realizer/speech/audio.hpp"
#include "dubravka/realizer/speech/tts.hpp"

namespace dubravka::app {
namespace {

struct EvalArgs {
  std::string corpus = "tests/data/visitor_questions.tsv";
  std::string script = "scripts/dubrovnik.aiml";
  std::string half = "both";
  bool spoken = false;
  std::string voices = "en-us,en+m3,en+f2";  // espeak-ng voices[/rate], e.g. en-gb-x-rp/150
  bool quiet = false;                        // spoken: no line per question
  bool decisions = false;                    // spoken: each recognition pass's scores under its line
  bool without_own_examples = false;         // each question without the d:example that is it
  bool examples = false;                     // the script's own examples as the corpus (all "author")
  std::vector<std::string> asr_options;      // NAME=VALUE (asr::set_recognizer_option)
  asr::RecognizerOptions recognizer;         // the defaults with asr_options applied
};

// espeak-ng 1.51 keeps synthesis state from one utterance to the next that no call resets (wavegen's
// pitch flutter index and wave phase, the C library's rand() for noise), so a question came out a few
// samples longer or shorter, and sounded different, after other questions: the spoken figures changed
// with the corpus's order. Each question is said in a child forked from this process, which itself
// never synthesizes, so every question starts from the same engine state. nullopt: fork or pipe failed.
std::optional<realizer::speech::AudioBuffer> say_afresh(const std::string& text, const realizer::speech::Voice& voice) {
  int fds[2];
  if (pipe(fds) != 0) return std::nullopt;
  std::fflush(stdout);
  const pid_t child = fork();
  if (child < 0) {
    close(fds[0]);
    close(fds[1]);
    return std::nullopt;
  }
  if (child == 0) {
    close(fds[0]);
    const realizer::speech::Synthesis said = realizer::speech::Tts::instance().say(text, voice);
    const std::int64_t header[2] = {said.sample_rate, static_cast<std::int64_t>(said.samples.size())};
    auto put = [&](const void* data, std::size_t n) {
      for (auto* p = static_cast<const char*>(data); n > 0;) {
        const ssize_t w = write(fds[1], p, n);
        if (w <= 0) _exit(1);
        p += w;
        n -= static_cast<std::size_t>(w);
      }
    };
    put(header, sizeof header);
    put(said.samples.data(), said.samples.size() * sizeof(std::int16_t));
    _exit(0);
  }
  close(fds[1]);
  std::vector<char> bytes;
  char buffer[65536];
  for (ssize_t r; (r = read(fds[0], buffer, sizeof buffer)) != 0;) {
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) break;
    bytes.insert(bytes.end(), buffer, buffer + r);
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  std::int64_t header[2];
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || bytes.size() < sizeof header) return std::nullopt;
  std::memcpy(header, bytes.data(), sizeof header);
  if (bytes.size() != sizeof header + static_cast<std::size_t>(header[1]) * sizeof(std::int16_t)) return std::nullopt;
  realizer::speech::AudioBuffer out;
  out.sample_rate = static_cast<int>(header[0]);
  out.samples.resize(static_cast<std::size_t>(header[1]));
  std::memcpy(out.samples.data(), bytes.data() + sizeof header, out.samples.size() * sizeof(std::int16_t));
  return out;
}

// A question said by one voice, heard as the kiosk hears it in the conversation's state: 16 kHz with
// half a second of silence either side (the endpointer needs the pause), one recognizer per state.
class SpokenHearing {
 public:
  SpokenHearing(realizer::speech::Voice voice, const EvalArgs& args)
      : voice_(std::move(voice)), quiet_(args.quiet), decisions_(args.decisions), recognizer_(args.recognizer) {}
  std::optional<dialogue::HeardText> operator()(const std::string& question, const dialogue::Engine& engine) {
    const std::optional<realizer::speech::AudioBuffer> said = say_afresh(question, voice_);
    if (!said) throw std::runtime_error("could not say \"" + question + "\" in a child process");
    realizer::speech::AudioBuffer audio = realizer::speech::resample(*said, 16000);
    std::vector<std::int16_t> padded(8000, 0);
    padded.insert(padded.end(), audio.samples.begin(), audio.samples.end());
    padded.resize(padded.size() + 8000, 0);
    // The state's recognition from the engine's own script: with --without-own-examples that is the
    // copy without the question's d:example, so the language model has not learnt the question either
    // (from the script file it had, and the authoring half's spoken figure measured memory).
    const dialogue::Grammar g = dialogue::state_grammar(engine.script(), engine.state());
    RecognitionGrammar grammar;
    grammar.name = engine.state();
    grammar.jsgf = g.jsgf;
    grammar.keywords = g.keywords;
    grammar.sentences = g.sentences;
    std::string key = grammar.name + '\x1e' + grammar.jsgf;
    for (auto& s : grammar.sentences) key += '\x1f' + s;
    auto& [hearing, in_force] = by_state_[engine.state()];
    if (!hearing) hearing = std::make_unique<kiosk::StateHearing>(grammar, recognizer_);
    else if (key != in_force) hearing->set_grammar(grammar);  // the recognizer keeps the searches it made before
    in_force = key;
    const kiosk::Heard heard = hearing->hear(padded);
    if (!quiet_) std::printf("heard %-10s \"%s\" -> \"%s\"\n", voice_.name.c_str(), question.c_str(), heard.text.c_str());
    if (!quiet_ && decisions_)
      for (auto& d : heard.decisions) std::printf("    %s\n", d.c_str());
    if (heard.text.empty()) return std::nullopt;
    return dialogue::HeardText(heard.text, heard.alternatives);
  }

 private:
  realizer::speech::Voice voice_;
  bool quiet_;
  bool decisions_;
  asr::RecognizerOptions recognizer_;
  // Per state: its recognizer and the grammar in force.
  std::map<std::string, std::pair<std::unique_ptr<kiosk::StateHearing>, std::string>> by_state_;
};

std::vector<realizer::speech::Voice> parse_voices(const std::string& list) {
  std::vector<realizer::speech::Voice> voices;
  std::istringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item.empty()) continue;
    realizer::speech::Voice v;
    const auto slash = item.find('/');
    v.name = item.substr(0, slash);
    if (slash != std::string::npos) v.rate = std::stoi(item.substr(slash + 1));
    voices.push_back(v);
  }
  return voices;
}

void print_rates(const char* half, const char* what, const dialogue::Rates& r, bool out_of_scope) {
  std::printf("%-8s %-13s %4d questions: %s %5.1f %%  clarification %5.1f %%  %s %5.1f %%\n", half, what, r.total,
              out_of_scope ? "declined" : "appropriate", r.share(r.appropriate), r.share(r.clarification),
              out_of_scope ? "answered as a topic" : "wrong", r.share(r.wrong));
}

int run_eval(EvalArgs& args) {
  if (!apply_asr_options(args.recognizer, args.asr_options, "dubravka eval-dialogue")) return 2;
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
  if (args.examples) corpus = dialogue::examples_as_corpus(*load.script);
  std::vector<dialogue::CorpusQuestion> asked;
  for (auto& q : corpus) {
    if (args.half == "both" || q.split == args.half) asked.push_back(q);
  }
  dialogue::Evaluation eval;
  if (!args.spoken) {
    eval = args.without_own_examples ? dialogue::evaluate_without_own_examples(load.script, asked, dialogue::hear_typed)
                                     : dialogue::evaluate(load.script, asked, dialogue::hear_typed);
  } else {
    std::vector<realizer::speech::Voice> voices;
    try {
      voices = parse_voices(args.voices);
    } catch (const std::exception&) {
      std::cerr << "dubravka eval-dialogue: --voices '" << args.voices << "': expected VOICE[/RATE],...\n";
      return 2;
    }
    for (const auto& voice : voices) {
      if (!realizer::speech::Tts::instance().has_voice(voice.name)) {
        std::cerr << "dubravka eval-dialogue: espeak-ng has no voice '" << voice.name << "'\n";
        return 2;
      }
      auto hearing = std::make_shared<SpokenHearing>(voice, args);
      auto hear = [hearing](const std::string& q, const dialogue::Engine& e) { return (*hearing)(q, e); };
      dialogue::Evaluation one;
      try {
        one = args.without_own_examples ? dialogue::evaluate_without_own_examples(load.script, asked, hear)
                                        : dialogue::evaluate(load.script, asked, hear);
      } catch (const std::runtime_error& e) {
        std::cerr << "dubravka eval-dialogue: " << e.what() << "\n";
        return 1;
      }
      for (const char* half : {"author", "heldout"}) {
        if (args.half != "both" && args.half != half) continue;
        std::printf("voice %s/%d:\n", voice.name.c_str(), voice.rate);
        print_rates(half, "in scope", one.rates(half, false), false);
        print_rates(half, "out of scope", one.rates(half, true), true);
      }
      for (auto& j : one.judged) eval.judged.push_back(std::move(j));
    }
    std::printf("all voices:\n");
  }
  for (auto& j : eval.judged) {
    if (j.question.split != "author" || j.verdict == dialogue::Verdict::Appropriate) continue;
    std::string ids;
    for (auto& id : j.answer_ids) ids += (ids.empty() ? "" : ",") + id;
    std::printf("miss %s:%d  %-13s \"%s\" -> %s [%s]%s\n", (args.examples ? args.script : args.corpus).c_str(), j.question.line,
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
  auto* cmd = root.add_subcommand("eval-dialogue", "Measure how a script answers the visitor-question corpus (typed, or --spoken)");
  cmd->add_option("--corpus", args->corpus, "Tab-separated questions, targets and halves")->capture_default_str();
  cmd->add_option("--script", args->script, "The dialogue script")->capture_default_str();
  cmd->add_option("--half", args->half, "Which half to run")->check(CLI::IsMember({"author", "heldout", "both"}))
      ->capture_default_str();
  cmd->add_flag("--spoken", args->spoken, "Say each question with each voice and recognize it as the kiosk does in that state");
  cmd->add_option("--voices", args->voices, "Spoken: espeak-ng voices, VOICE[/RATE] comma-separated")->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "Spoken: no line per question heard");
  cmd->add_flag("--decisions", args->decisions, "Spoken: print each recognition pass's hypothesis and scores under its line");
  cmd->add_flag("--without-own-examples", args->without_own_examples,
                "Ask each question of the script without the d:example that is that question (generalization, for tuning on the authoring half)");
  cmd->add_flag("--examples", args->examples,
                "Ask the script's own d:example questions instead of the corpus (with --without-own-examples: leave-one-out, for tuning)");
  cmd->add_option("--asr-option", args->asr_options, "Spoken: a recognizer threshold NAME=VALUE (asr/README.md); repeatable");
  cmd->callback([args, &exit_code] { exit_code = run_eval(*args); });
}

}  // namespace dubravka::app
