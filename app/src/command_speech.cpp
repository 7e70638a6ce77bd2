// `dubravka speech` (issue 5): say (text -> WAV + word/phoneme/viseme events as JSON lines),
// voices, train-timing (command_speech_train.cpp, with a progress bar) and eval-timing
// (command_speech_eval.cpp: thesis Table 1 and whole utterances).
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "command_speech.hpp"
#include "dubravka/app/commands.hpp"
#include "dubravka/core/face_channels.hpp"
#include "dubravka/core/paths.hpp"
#include "dubravka/realizer/speech/audio.hpp"
#include "dubravka/realizer/speech/corpus.hpp"
#include "dubravka/realizer/speech/lipsync.hpp"
#include "dubravka/realizer/speech/tts.hpp"

namespace dubravka::app {
namespace speech_cli {

std::vector<std::string> capped(const std::vector<std::string>& v, std::size_t n) {
  if (v.size() <= n) return v;
  // An even spread over the corpus, not just its first files.
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back(v[i * v.size() / n]);
  return out;
}


// The tour's multi-sentence utterances (scripts/dubrovnik.aiml unless `script` names another).
std::vector<std::string> tour_utterances(const std::string& script) {
  std::string error;
  std::vector<std::string> tour = script_utterances(script.empty() ? project_dir() / kTourScript : std::filesystem::path(script), &error);
  if (!error.empty()) spdlog::warn("{} (no tour utterances)", error);
  return tour;
}

}  // namespace speech_cli

namespace {

using namespace speech_cli;

struct SayArgs {
  std::string text;
  bool ssml = false;
  Voice voice;
  std::string out;
  std::string events = "-";
  double fps = 50;
  bool play = false;
  std::string device;
};

int run_say(const SayArgs& a) {
  Tts& tts = Tts::instance();
  if (!tts.available()) {
    spdlog::error("{}", tts.init_error());
    return 1;
  }
  Synthesis s = a.ssml ? tts.say_ssml(a.text, a.voice) : tts.say(a.text, a.voice);
  for (const std::string& w : s.warnings) spdlog::warn("{}", w);
  std::ofstream file;
  std::ostream* out = &std::cout;
  if (a.events != "-") {
    file.open(a.events);
    if (!file) {
      spdlog::error("cannot write {}", a.events);
      return 1;
    }
    out = &file;
  }
  auto r3 = [](double v) { return std::round(v * 1000) / 1000; };
  for (const std::string& w : s.warnings) *out << nlohmann::json{{"type", "warning"}, {"text", w}}.dump() << "\n";
  for (double t : s.sentence_starts) *out << nlohmann::json{{"type", "sentence"}, {"start", r3(t)}}.dump() << "\n";
  for (const SynthWord& w : s.words)
    *out << nlohmann::json{{"type", "word"}, {"text", w.text}, {"start", r3(w.start)}, {"end", r3(w.end)}, {"spoken", w.spoken}}.dump() << "\n";
  for (const SynthMark& m : s.marks)
    *out << nlohmann::json{{"type", "mark"}, {"name", m.name}, {"time", r3(m.time)}, {"from_event", m.from_event}}.dump() << "\n";
  for (const SynthPhoneme& p : s.phonemes) {
    VisemePair v = viseme_of_espeak(p.name);
    *out << nlohmann::json{{"type", "phoneme"}, {"name", p.name}, {"start", r3(p.start)}, {"end", r3(p.end)},
                           {"viseme", std::string(face::kVisemes[static_cast<std::size_t>(v.first)])}}.dump()
         << "\n";
  }
  LipSync lips = LipSync::from_synthesis(s);
  double step = 1.0 / std::max(1.0, a.fps);
  for (double t = 0; t <= s.duration() + 1e-9; t += step) {
    MouthFrame f = lips.at(t);
    nlohmann::json weights = nlohmann::json::object();
    for (std::size_t i = 0; i < f.visemes.size(); ++i)
      if (f.visemes[i] > 0.005f) weights[std::string(face::kVisemes[i])] = std::round(f.visemes[i] * 1000) / 1000;
    *out << nlohmann::json{{"type", "viseme"}, {"time", r3(t)}, {"weights", weights}, {"jaw", std::round(f.jaw * 1000) / 1000}}.dump() << "\n";
  }
  out->flush();
  if (!a.out.empty()) {
    std::string error;
    if (!write_wav(a.out, AudioBuffer{s.sample_rate, s.samples}, &error)) {
      spdlog::error("{}", error);
      return 1;
    }
  }
  if (a.play) {
    AudioOutput::Options o;
    o.device = a.device;
    o.sample_rate = s.sample_rate;
    AudioOutput output(o);
    std::string warning;
    if (!output.open(&warning)) {
      spdlog::warn("{}", warning);
    } else {
      output.play(s.samples.data(), s.samples.size());
      SystemClock clock;
      while (output.playing()) clock.sleep_until(clock.now() + std::chrono::milliseconds(20));
    }
  }
  return 0;
}

}  // namespace

void add_speech_command(CLI::App& root, int& exit_code) {
  CLI::App* cmd = root.add_subcommand("speech", "Text to speech, lip sync and the word-timing network (say, train-timing, eval-timing)");
  cmd->require_subcommand(1);

  auto say = std::make_shared<SayArgs>();
  CLI::App* sy = cmd->add_subcommand("say", "Speak TEXT with espeak-ng: WAV (--out) and word, phoneme, mark and viseme events as JSON lines");
  sy->add_option("text", say->text, "Text (or SSML with --ssml)")->required();
  sy->add_flag("--ssml", say->ssml, "TEXT is SSML (<mark name> events are reported)");
  sy->add_option("--voice", say->voice.name, "espeak-ng voice (en+f3, en-us+f2, hr, ...)");
  sy->add_option("--rate", say->voice.rate, "Words per minute (80..450)");
  sy->add_option("--pitch", say->voice.pitch, "Pitch 0..100");
  sy->add_option("--volume", say->voice.volume, "Volume 0..200");
  sy->add_option("--out", say->out, "Write the audio to this WAV file");
  sy->add_option("--events", say->events, "Where the JSON lines go (default: standard output)");
  sy->add_option("--fps", say->fps, "Viseme frames per second (default 50)");
  sy->add_flag("--play", say->play, "Play through the sound card (a missing device is a warning)");
  sy->add_option("--device", say->device, "Output device: index or part of its name");
  sy->callback([say, &exit_code] { exit_code = run_say(*say); });

  CLI::App* vo = cmd->add_subcommand("voices", "List espeak-ng voices and audio output devices");
  vo->callback([&exit_code] {
    for (const std::string& v : Tts::instance().voices()) std::cout << "voice  " << v << "\n";
    for (const std::string& d : AudioOutput::devices()) std::cout << "device " << d << "\n";
    exit_code = 0;
  });

  auto train = std::make_shared<SpeechTrainArgs>();
  CLI::App* t = cmd->add_subcommand("train-timing", "Measure word durations with espeak-ng on the corpora and train the word-timing networks");
  t->add_option("--lang", train->languages, "Languages to train (en: fortunes, hr: Croatian message catalogues)")->delimiter(',');
  t->add_option("--out", train->out_dir, "Folder for the weights (default: the project's assets/timing)");
  t->add_option("--max-sentences", train->max_sentences, "Training sentences per language");
  t->add_option("--epochs", train->epochs, "Epochs of our network");
  t->add_option("--thesis-epochs", train->thesis_epochs, "Epochs of the thesis-layout baseline");
  t->add_option("--hidden", train->hidden1, "Units in our network's first hidden layer");
  t->add_option("--hidden2", train->hidden2, "Units in our network's second hidden layer");
  t->add_option("--cache", train->cache_dir, "Folder keeping the espeak-ng measurements between runs (<voice>.train.tsv)");
  t->add_option("--onset-weight", train->onset_weight, "Weight of the onsets' errors (the running sums) against the words' own");
  t->add_option("--max-utterances", train->max_utterances, "Whole utterances joined from the training sentences (0: sentences only)");
  t->add_option("--script", train->script, "Dialogue script whose training-side utterances are learned whole (default scripts/dubrovnik.aiml; English)");
  t->add_flag("--quiet", train->quiet, "No progress bar");
  t->add_flag("--validate", train->validate,
              "Leave every tenth joined training utterance and its sentences out of training, report the network on them, write nothing "
              "(settings are chosen on this, never on the held-out side)");
  t->add_flag("--no-final-identity{false}", train->final_identity,
              "A clause's last word without its identity inputs (the word, its neighbours, its phoneme string); kept in the weights "
              "file (version 8)");
  t->add_option("--members", train->members,
                "Networks trained with seeds seed, seed+1, ... on the same data, their predictions averaged (1; more: weights version 8)");
  t->add_flag("--ours-only", train->ours_only, "Train and write our network only (the thesis baseline's file is left as it is)");
  t->add_option("--seed", train->seed, "Seed of our network's initial weights and batch order (1; another shows run-to-run spread)");
  t->add_flag("--measure-only", train->measure_only,
              "Measure into --cache only (the joined utterances first, then the sentences), train nothing: a second process can fill "
              "the joined utterances' cache while another measures the sentences");
  t->add_option("--words", train->words_out,
                "With --validate: write every validation word of the joined utterances (utterance, index, word, phonemes, "
                "sentence end, espeak-ng's duration and onset, ours) to this TSV file, for error analysis");
  t->add_option("--timing-version", train->version, "Network inputs: 7 (espeak-ng's measured lengths on clause-final words) or 6");
  t->callback([train, &exit_code] { exit_code = run_train(*train); });

  auto eval = std::make_shared<SpeechEvalArgs>();
  CLI::App* e = cmd->add_subcommand("eval-timing", "Thesis Table 1 on held-out sentences (sync words 500 ms and 1500 ms after the start), then every word of whole utterances");
  e->add_option("--lang", eval->languages, "Languages")->delimiter(',');
  e->add_option("--weights", eval->weights_dir, "Folder with the weights (default: assets/timing)");
  e->add_option("--max-sentences", eval->max_sentences, "Held-out sentences per language");
  e->add_option("--cache", eval->cache_dir, "Folder keeping the espeak-ng measurements between runs (<voice>.eval.tsv)");
  e->add_option("--max-utterances", eval->max_utterances, "Whole utterances per set joined from the corpus sentences");
  e->add_option("--script", eval->script, "Dialogue script whose utterances are measured whole (default scripts/dubrovnik.aiml; English)");
  e->add_option("--worst", eval->worst, "List the N largest whole-utterance errors of our network per set");
  e->add_option("--words", eval->words_out, "Append every whole-utterance word's onsets (set, utterance, word index, word, espeak-ng's, ours) to this TSV file");
  e->add_flag("--json", eval->json, "One JSON object per table column (whole-utterance columns: \"measure\": \"whole\", \"set\")");
  e->add_flag("--measure-only", eval->measure_only,
              "Measure the held-out and whole-utterance texts into --cache and evaluate nothing (no figure is printed): the measuring "
              "can run while a network trains");
  e->callback([eval, &exit_code] { exit_code = run_eval(*eval); });
}

}  // namespace dubravka::app
