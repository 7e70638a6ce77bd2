// `dubravka speech` (issue 5): say (text -> WAV + word/phoneme/viseme events as JSON lines),
// voices, train-timing (with a progress bar) and eval-timing (thesis Table 1).
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "dubravka/app/commands.hpp"
#include "dubravka/core/face_channels.hpp"
#include "dubravka/core/paths.hpp"
#include "dubravka/realizer/speech/audio.hpp"
#include "dubravka/realizer/speech/corpus.hpp"
#include "dubravka/realizer/speech/lipsync.hpp"
#include "dubravka/realizer/speech/tts.hpp"
#include "dubravka/realizer/speech/word_timing.hpp"

namespace dubravka::app {
namespace {

using namespace dubravka::realizer::speech;

// One line on stderr, redrawn: [#####.....] 42% what
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled) {}
  ~ProgressBar() { finish(); }
  void operator()(std::size_t done, std::size_t total, const std::string& what) {
    if (!enabled_ || total == 0) return;
    int pct = static_cast<int>(100.0 * static_cast<double>(done) / static_cast<double>(total));
    if (pct == last_pct_ && what == last_what_) return;
    if (what != last_what_ && !last_what_.empty()) std::fputc('\n', stderr);
    last_pct_ = pct, last_what_ = what;
    int filled = pct * 30 / 100;
    std::fprintf(stderr, "\r[%s%s] %3d%% %s", std::string(static_cast<std::size_t>(filled), '#').c_str(),
                 std::string(static_cast<std::size_t>(30 - filled), '.').c_str(), pct, what.c_str());
    std::fflush(stderr);
    open_ = true;
  }
  void finish() {
    if (open_) std::fputc('\n', stderr);
    open_ = false;
    last_what_.clear();
    last_pct_ = -1;
  }

 private:
  bool enabled_;
  bool open_ = false;
  int last_pct_ = -1;
  std::string last_what_;
};

std::string default_voice(const std::string& lang) { return lang == "hr" ? "hr" : "en+f3"; }

struct TrainArgs {
  std::vector<std::string> languages{"en", "hr"};
  std::string out_dir;
  std::size_t max_sentences = 20000;
  int epochs = 20;
  int thesis_epochs = 40;
  int hidden1 = 96, hidden2 = TrainOptions{}.hidden2;  // the committed en+f3 weights (issue 21)
  std::size_t max_utterances = 8000;
  double onset_weight = TrainOptions{}.onset_weight;
  std::string cache_dir;
  std::string script;
  bool quiet = false;
};

// <dir>/<voice>.<part>.tsv, or nothing when no cache folder was given.
std::filesystem::path cache_file(const std::string& dir, const std::string& voice, const char* part) {
  if (dir.empty()) return {};
  return std::filesystem::path(dir) / (timing_weights_path(voice).stem().string() + "." + part + ".tsv");
}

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

int run_train(const TrainArgs& a) {
  for (const std::string& lang : a.languages) {
    Corpus corpus = load_corpus(lang);
    for (const std::string& w : corpus.warnings) spdlog::warn("{}", w);
    if (corpus.train.empty()) return 1;
    Voice voice;
    voice.name = default_voice(lang);
    voice.rate = TimingNetwork::kReferenceRate;
    std::vector<std::string> train = capped(corpus.train, a.max_sentences);
    spdlog::info("{}: {} training sentences of {} ({} held out for eval-timing), voice {}", lang, train.size(), corpus.train.size(),
                 corpus.eval.size(), voice.name);
    ProgressBar bar(!a.quiet);
    auto progress = [&bar](std::size_t d, std::size_t t, const std::string& w) { bar(d, t, w); };
    std::string cache_error;
    std::vector<Utterance> data = measure_all_cached(train, voice, cache_file(a.cache_dir, voice.name, "train"), progress, &cache_error);
    if (!cache_error.empty()) spdlog::warn("{} (the measurements are not kept)", cache_error);
    RateTable rates = measure_rates(train, voice, progress);
    std::size_t words = 0;
    for (const Utterance& u : data) words += u.words.size();
    bar.finish();
    spdlog::info("{}: {} words measured", lang, words);

    // Whole utterances too (training sentences joined, and for English the tour's own on the training
    // side of its split), so that our network learns the pauses between sentences; the baseline keeps
    // the sentences alone.
    std::vector<std::string> whole = capped(joined_utterances(train), a.max_utterances);
    if (lang == "en")
      for (const std::string& u : tour_utterances(a.script))
        if (!held_out(u)) whole.push_back(u);
    std::vector<Utterance> net_data = data;
    if (!whole.empty()) {
      std::vector<Utterance> whole_data =
          measure_all_cached(whole, voice, cache_file(a.cache_dir, voice.name, "train-whole"), progress, &cache_error);
      bar.finish();
      spdlog::info("{}: {} whole utterances measured", lang, whole_data.size());
      net_data.insert(net_data.end(), whole_data.begin(), whole_data.end());
    }

    TimingNetwork net;
    net.voice = voice.name;
    net.rates = rates;
    TrainOptions options;
    options.epochs = a.epochs;
    options.hidden1 = a.hidden1;
    options.hidden2 = a.hidden2;
    options.onset_weight = a.onset_weight;
    net.train(net_data, options, progress);
    bar.finish();
    ThesisNetworks thesis;
    thesis.voice = voice.name;
    thesis.rates = rates;
    thesis.train(data, a.thesis_epochs, 1, progress);
    bar.finish();
    spdlog::info("{}: mean duration error on training words {:.1f} ms", lang, net.mean_error(data) * 1000);

    std::filesystem::path ours = timing_weights_path(voice.name), theirs = timing_weights_path(voice.name, true);
    if (!a.out_dir.empty()) ours = std::filesystem::path(a.out_dir) / ours.filename(), theirs = std::filesystem::path(a.out_dir) / theirs.filename();
    std::string error;
    if (!net.save(ours, &error) || !thesis.save(theirs, &error)) {
      spdlog::error("{}", error);
      return 1;
    }
    spdlog::info("{}: wrote {} and {}", lang, ours.string(), theirs.string());
  }
  return 0;
}

struct EvalArgs {
  std::vector<std::string> languages{"en", "hr"};
  std::string weights_dir;
  std::size_t max_sentences = 4000;
  std::size_t max_utterances = 600;
  std::string cache_dir;
  std::string script;
  std::size_t worst = 0;
  std::string words_out;
  bool json = false;
};

// A column's heading: "500 ms net" for Table 1, the set's name for whole utterances (interval 0).
std::string heading(const std::string& name, const TimingEval& e) {
  if (e.interval <= 0) return name;
  return std::to_string(static_cast<int>(std::lround(e.interval * 1000))) + " ms " + name;
}

void print_table(const std::string& title, const std::vector<std::pair<std::string, TimingEval>>& cols, const char* first = "Time interval") {
  std::printf("%s\n", title.c_str());
  std::printf("%-34s", first);
  for (auto& [name, e] : cols) std::printf(" %14s", heading(name, e).c_str());
  std::printf("\n");
  auto row = [&](const char* label, auto f) {
    std::printf("%-34s", label);
    for (auto& c : cols) std::printf(" %14s", f(c.second).c_str());
    std::printf("\n");
  };
  auto pct = [](double v) { char b[32]; std::snprintf(b, sizeof b, "%.2f %%", v * 100); return std::string(b); };
  auto ms = [](double v) { char b[32]; std::snprintf(b, sizeof b, "%.1f ms", v * 1000); return std::string(b); };
  row("No. of words handled", [](const TimingEval& e) { return std::to_string(e.handled); });
  row("Alignment rate (error <= 80 ms)", [&](const TimingEval& e) { return pct(e.within80); });
  row("Alignment rate (error <= 40 ms)", [&](const TimingEval& e) { return pct(e.within40); });
  row("Alignment rate (error <= 10 ms)", [&](const TimingEval& e) { return pct(e.within10); });
  row("Largest deviation", [&](const TimingEval& e) { return ms(e.largest); });
  row("Smallest deviation", [&](const TimingEval& e) { return ms(e.smallest); });
  row("Average deviation", [&](const TimingEval& e) { return ms(e.mean); });
  std::printf("\n");
}

nlohmann::json eval_json(const std::string& lang, const Voice& voice, const std::string& model, const TimingEval& e) {
  return {{"language", lang}, {"voice", voice.name}, {"model", model}, {"interval", e.interval}, {"handled", e.handled},
          {"within80", e.within80}, {"within40", e.within40}, {"within10", e.within10}, {"largest", e.largest},
          {"smallest", e.smallest}, {"mean", e.mean}};
}

// One column of the whole-utterance table: a set of utterances, one model.
struct WholeColumn {
  std::string set, model;
  std::size_t utterances = 0;
  TimingEval eval;
  std::vector<WordError> worst;
  std::vector<std::string> texts;
};

// --words: every word of every whole utterance, our network's onset beside espeak-ng's (appended, TSV).
void write_word_onsets(const std::string& file, const std::string& set, const TimingNetwork& net, const std::vector<Utterance>& data, int rate) {
  std::ofstream out(file, std::ios::app);
  if (!out) {
    spdlog::warn("cannot write {}", file);
    return;
  }
  for (std::size_t u = 0; u < data.size(); ++u) {
    std::vector<double> predicted = net.starts(data[u].words, rate);
    for (std::size_t i = 0; i < data[u].words.size(); ++i)
      out << set << '\t' << u << '\t' << i << '\t' << data[u].words[i] << '\t' << data[u].starts[i] << '\t' << predicted[i] << '\n';
  }
}

// The whole-utterance sets of a language, each split like the sentences (held_out()): utterances joined
// from held-out sentences and from training sentences, and for English the tour's own utterances
// (scripts/dubrovnik.aiml) split by a hash of the utterance. Measured with espeak-ng (or the cache).
std::vector<WholeColumn> whole_columns(const EvalArgs& a, const std::string& lang, const Voice& voice, const TimingNetwork& net,
                                       const ThesisNetworks& thesis, const Corpus& corpus) {
  std::vector<std::pair<std::string, std::vector<std::string>>> sets;
  sets.emplace_back("heldout", capped(joined_utterances(corpus.eval), a.max_utterances));
  if (lang == "en") {
    std::vector<std::string> tour_heldout, tour_author;
    for (const std::string& u : tour_utterances(a.script)) (held_out(u) ? tour_heldout : tour_author).push_back(u);
    sets.emplace_back("tour-heldout", tour_heldout);
    sets.emplace_back("tour-author", tour_author);
  }
  sets.emplace_back("author", capped(joined_utterances(corpus.train), a.max_utterances));
  std::vector<WholeColumn> out;
  for (auto& [name, texts] : sets) {
    if (texts.empty()) continue;
    std::string cache_error;
    std::vector<Utterance> data = measure_all_cached(texts, voice, cache_file(a.cache_dir, voice.name, ("whole-" + name).c_str()), {}, &cache_error);
    if (!cache_error.empty()) spdlog::warn("{} (the measurements are not kept)", cache_error);
    std::vector<std::string> kept;
    for (const Utterance& u : data) {
      std::string t;
      for (const std::string& w : u.words) t += (t.empty() ? "" : " ") + w;
      kept.push_back(t);
    }
    if (!a.words_out.empty()) write_word_onsets(a.words_out, lang + " " + name, net, data, voice.rate);
    for (const char* model : {"net", "thesis"}) {
      WholeColumn c{name, model, data.size(), {}, {}, kept};
      const DurationModel& m = std::string(model) == "net" ? static_cast<const DurationModel&>(net) : thesis;
      c.eval = evaluate_whole(m, data, voice.rate, a.worst > 0 ? &c.worst : nullptr, a.worst);
      out.push_back(std::move(c));
    }
  }
  return out;
}

int run_eval(const EvalArgs& a) {
  int status = 0;
  for (const std::string& lang : a.languages) {
    Corpus corpus = load_corpus(lang);
    for (const std::string& w : corpus.warnings) spdlog::warn("{}", w);
    if (corpus.eval.empty()) { status = 1; continue; }
    Voice voice;
    voice.name = default_voice(lang);
    std::filesystem::path ours = timing_weights_path(voice.name), theirs = timing_weights_path(voice.name, true);
    if (!a.weights_dir.empty()) ours = std::filesystem::path(a.weights_dir) / ours.filename(), theirs = std::filesystem::path(a.weights_dir) / theirs.filename();
    TimingNetwork net;
    ThesisNetworks thesis;
    std::string error;
    if (!net.load(ours, &error) || !thesis.load(theirs, &error)) {
      spdlog::error("{} (run 'dubravka speech train-timing' first)", error);
      status = 1;
      continue;
    }
    std::string cache_error;
    std::vector<Utterance> data = measure_all_cached(capped(corpus.eval, a.max_sentences), voice, cache_file(a.cache_dir, voice.name, "eval"), {}, &cache_error);
    if (!cache_error.empty()) spdlog::warn("{} (the measurements are not kept)", cache_error);
    std::vector<std::pair<std::string, TimingEval>> cols;
    for (double interval : {0.5, 1.5}) {
      cols.emplace_back("net", evaluate(net, data, interval, voice.rate));
      cols.emplace_back("thesis", evaluate(thesis, data, interval, voice.rate));
    }
    std::vector<WholeColumn> whole = whole_columns(a, lang, voice, net, thesis, corpus);
    if (a.json) {
      for (auto& [name, e] : cols) std::cout << eval_json(lang, voice, name, e).dump() << "\n";
      for (const WholeColumn& c : whole) {
        nlohmann::json j = eval_json(lang, voice, c.model, c.eval);
        j["measure"] = "whole";
        j["set"] = c.set;
        j["utterances"] = c.utterances;
        std::cout << j.dump() << "\n";
      }
    } else {
      print_table("Word timing, " + lang + " (voice " + voice.name + ", " + std::to_string(voice.rate) + " wpm), " +
                      std::to_string(data.size()) + " held-out sentences: our network (net) vs the thesis layout (thesis)",
                  cols);
      std::vector<std::pair<std::string, TimingEval>> wcols;
      std::string sets;
      for (const WholeColumn& c : whole) {
        wcols.emplace_back(c.set + " " + c.model, c.eval);
        if (c.model == "net") sets += (sets.empty() ? "" : ", ") + c.set + " " + std::to_string(c.utterances);
      }
      if (!wcols.empty())
        print_table("Whole utterances, " + lang + ": every word's onset from the utterance start (utterances: " + sets + ")", wcols, "Set");
      for (const WholeColumn& c : whole) {
        if (c.model != "net" || c.worst.empty()) continue;
        std::printf("Largest errors, %s net:\n", c.set.c_str());
        for (const WordError& w : c.worst)
          std::printf("  %+7.0f ms  %-16s word %zu at %.3f s: %s\n", (w.predicted - w.actual) * 1000, w.word.c_str(), w.index, w.actual,
                      c.texts[w.utterance].c_str());
        std::printf("\n");
      }
    }
  }
  return status;
}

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

  auto train = std::make_shared<TrainArgs>();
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
  t->callback([train, &exit_code] { exit_code = run_train(*train); });

  auto eval = std::make_shared<EvalArgs>();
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
  e->callback([eval, &exit_code] { exit_code = run_eval(*eval); });
}

}  // namespace dubravka::app
