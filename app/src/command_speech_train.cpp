// `dubravka speech train-timing`: measures word onsets with espeak-ng (each text from a fresh engine
// state, measure()), trains our network and the thesis-layout baseline, writes the weights.
#include <spdlog/spdlog.h>

#include "command_speech.hpp"
#include "dubravka/realizer/speech/corpus.hpp"

namespace dubravka::app::speech_cli {

int run_train(const SpeechTrainArgs& a) {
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

}  // namespace dubravka::app::speech_cli
