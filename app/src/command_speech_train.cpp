// `dubravka speech train-timing`: measures word onsets with espeak-ng (each text from a fresh engine
// state, measure()), trains our network and the thesis-layout baseline, writes the weights.
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <unordered_set>

#include "command_speech.hpp"
#include "dubravka/realizer/speech/corpus.hpp"

namespace dubravka::app::speech_cli {
namespace {

std::string text_of(const Utterance& u) {
  std::string t;
  for (const std::string& w : u.words) t += (t.empty() ? "" : " ") + w;
  return t;
}

// Moves the utterances whose text is in `texts` out of `data`.
std::vector<Utterance> take(std::vector<Utterance>& data, const std::unordered_set<std::string>& texts) {
  std::vector<Utterance> taken, kept;
  for (Utterance& u : data) (texts.count(text_of(u)) ? taken : kept).push_back(std::move(u));
  data = std::move(kept);
  return taken;
}

// What --validate reports: the network on the left-out utterances and sentences, and its mean duration
// error by what follows the word (where the held-out gap was: clause-final words).
void report_validation(const std::string& lang, const TimingNetwork& net, const std::vector<Utterance>& whole,
                       const std::vector<Utterance>& sentences) {
  TimingEval w = evaluate_whole(net, whole, TimingNetwork::kReferenceRate);
  TimingEval t1 = evaluate(net, sentences, 0.5, TimingNetwork::kReferenceRate), t2 = evaluate(net, sentences, 1.5, TimingNetwork::kReferenceRate);
  std::array<double, 3> sum{};
  std::array<std::size_t, 3> count{};
  for (const Utterance& u : whole) {
    std::vector<double> d = net.durations(u.words, TimingNetwork::kReferenceRate);
    for (std::size_t i = 0; i < u.words.size(); ++i) {
      const int p = punctuation_class(u.words[i]);
      const std::size_t kind = p == 2 ? 0 : p == 1 ? 1 : p == 0 ? 2 : 0;
      sum[kind] += std::fabs(d[i] - u.duration(i)), ++count[kind];
    }
  }
  auto mean = [&](std::size_t k) { return count[k] ? sum[k] / static_cast<double>(count[k]) * 1000 : 0.0; };
  std::printf("validation %s (v%d): whole %zu utterances %zu words: within 80 ms %.2f %%, 40 ms %.2f %%, mean %.1f ms, largest %.0f ms; "
              "Table 1 (%zu sentences) 500 ms %.2f %%, 1500 ms %.2f %%; duration error before . ? ! %.1f ms, before , ; : %.1f ms, plain %.1f ms\n",
              lang.c_str(), net.version(), whole.size(), w.handled, w.within80 * 100, w.within40 * 100, w.mean * 1000, w.largest * 1000,
              sentences.size(), t1.within80 * 100, t2.within80 * 100, mean(0), mean(1), mean(2));
  std::fflush(stdout);
}

// --validate --words F: one row per validation word, what an error analysis of the clause ends needs
// (the phonemes as the network reads them, whether a sentence ends there, both durations and onsets).
bool write_validation_words(const std::string& file, const TimingNetwork& net, const std::vector<Utterance>& whole) {
  std::ofstream out(file);
  if (!out) return false;
  out << "utterance\tindex\twords\tword\tphonemes\tsentence_end\tcounted\tactual\tours\tactual_onset\tour_onset\n";
  for (std::size_t k = 0; k < whole.size(); ++k) {
    const Utterance& u = whole[k];
    std::vector<std::string> ph = net.phonemize(u.words);
    std::vector<double> d = net.predict(u.words, ph, TimingNetwork::kReferenceRate);
    std::vector<std::size_t> starts = TimingNetwork::sentence_starts(u.words);
    std::unordered_set<std::size_t> last;
    for (std::size_t s = 1; s < starts.size(); ++s) last.insert(starts[s] - 1);
    double onset = 0;
    for (std::size_t i = 0; i < u.words.size(); ++i) {
      out << k << '\t' << i << '\t' << u.words.size() << '\t' << u.words[i] << '\t' << ph[i] << '\t' << last.count(i) << '\t'
          << !core_word(u.words[i]).empty() << '\t' << u.duration(i) << '\t' << d[i] << '\t' << u.starts[i] << '\t' << onset << '\n';
      onset += d[i];
    }
  }
  return static_cast<bool>(out);
}

// The whole utterances learned besides the sentences: training sentences joined, and for English the
// tour's own on the training side of its split. `validation`: the part --validate leaves out.
std::vector<std::string> whole_texts(const std::vector<std::string>& train, const SpeechTrainArgs& a, const std::string& lang,
                                     std::unordered_set<std::string>* validation = nullptr) {
  std::vector<std::string> whole = capped(joined_utterances(train), a.max_utterances);
  if (validation) *validation = validation_texts(train, whole);
  if (lang == "en")
    for (const std::string& u : tour_utterances(a.script))
      if (!held_out(u)) whole.push_back(u);
  return whole;
}

}  // namespace

int run_train(const SpeechTrainArgs& a) {
  if (a.version == 7 && (!a.final_identity || a.members > 1)) {
    spdlog::error("--timing-version 7 keeps neither --no-final-identity nor --members");
    return 1;
  }
  start_measuring();  // before this process synthesizes or phonemizes: every text is measured from a fresh state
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
    if (a.measure_only) {
      measure_all_cached(whole_texts(train, a, lang), voice, cache_file(a.cache_dir, voice.name, "train-whole"), progress, &cache_error);
      measure_all_cached(train, voice, cache_file(a.cache_dir, voice.name, "train"), progress, &cache_error);
      bar.finish();
      if (!cache_error.empty()) spdlog::warn("{}", cache_error);
      spdlog::info("{}: measured into {}", lang, a.cache_dir);
      continue;
    }
    std::vector<Utterance> data = measure_all_cached(train, voice, cache_file(a.cache_dir, voice.name, "train"), progress, &cache_error);
    if (!cache_error.empty()) spdlog::warn("{} (the measurements are not kept)", cache_error);
    RateTable rates = a.validate ? RateTable{} : measure_rates(train, voice, progress);  // validation is at the reference rate
    std::size_t words = 0;
    for (const Utterance& u : data) words += u.words.size();
    bar.finish();
    spdlog::info("{}: {} words measured", lang, words);

    // Whole utterances too (training sentences joined, and for English the tour's own on the training
    // side of its split), so that our network learns the pauses between sentences; the baseline keeps
    // the sentences alone.
    std::unordered_set<std::string> validation;
    std::vector<std::string> whole = whole_texts(train, a, lang, a.validate ? &validation : nullptr);
    std::vector<Utterance> validation_sentences = take(data, validation), validation_whole;
    std::vector<Utterance> net_data = data;
    if (!whole.empty()) {
      std::vector<Utterance> whole_data =
          measure_all_cached(whole, voice, cache_file(a.cache_dir, voice.name, "train-whole"), progress, &cache_error);
      bar.finish();
      spdlog::info("{}: {} whole utterances measured", lang, whole_data.size());
      validation_whole = take(whole_data, validation);
      net_data.insert(net_data.end(), whole_data.begin(), whole_data.end());
    }
    if (a.validate)
      spdlog::info("{}: validation: {} joined utterances and {} sentences left out of training", lang, validation_whole.size(), validation_sentences.size());

    TimingNetwork net;
    net.voice = voice.name;
    net.rates = rates;
    if (a.version >= 7) {
      std::vector<std::string> said;  // the training side only (without the validation sentences)
      for (const std::string& t : train)
        if (!validation.count(t)) said.push_back(t);
      net.lengths = TimingNetwork::measure_lengths(said, voice.name);
      spdlog::info("{}: espeak-ng lengths of {} vowels measured", lang, net.lengths.vowels.size());
    }
    TrainOptions options;
    options.version = a.version;
    options.epochs = a.epochs;
    options.hidden1 = a.hidden1;
    options.hidden2 = a.hidden2;
    options.onset_weight = a.onset_weight;
    options.identity_on_final = a.final_identity;
    options.seed = a.seed;
    options.members = a.members;
    net.train(net_data, options, progress);
    bar.finish();
    if (a.validate) {
      report_validation(lang, net, validation_whole, validation_sentences);
      if (!a.words_out.empty() && !write_validation_words(a.words_out, net, validation_whole)) spdlog::error("cannot write {}", a.words_out);
      if (!a.out_dir.empty()) {  // the validation network itself, for analyses without training again (never assets/)
        std::string error;
        std::filesystem::path f = std::filesystem::path(a.out_dir) / (timing_weights_path(voice.name).stem().string() + ".validation.net");
        if (!net.save(f, &error)) spdlog::error("{}", error);
        else spdlog::info("{}: wrote {}", lang, f.string());
      }
      continue;
    }
    ThesisNetworks thesis;
    thesis.voice = voice.name;
    thesis.rates = rates;
    if (!a.ours_only) thesis.train(data, a.thesis_epochs, 1, progress);
    bar.finish();
    spdlog::info("{}: mean duration error on training words {:.1f} ms", lang, net.mean_error(data) * 1000);

    std::filesystem::path ours = timing_weights_path(voice.name), theirs = timing_weights_path(voice.name, true);
    if (!a.out_dir.empty()) ours = std::filesystem::path(a.out_dir) / ours.filename(), theirs = std::filesystem::path(a.out_dir) / theirs.filename();
    std::string error;
    if (!net.save(ours, &error) || (!a.ours_only && !thesis.save(theirs, &error))) {
      spdlog::error("{}", error);
      return 1;
    }
    spdlog::info("{}: wrote {}{}", lang, ours.string(), a.ours_only ? "" : " and " + theirs.string());
  }
  return 0;
}

}  // namespace dubravka::app::speech_cli
