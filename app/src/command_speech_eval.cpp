// `dubravka speech eval-timing`: thesis Table 1 on the held-out sentences, then every word of whole
// utterances (held-out and author sets), as tables or JSON lines.
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "command_speech.hpp"
#include "dubravka/realizer/speech/corpus.hpp"

namespace dubravka::app::speech_cli {
namespace {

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
std::vector<std::pair<std::string, std::vector<std::string>>> whole_sets(const SpeechEvalArgs& a, const std::string& lang, const Corpus& corpus) {
  std::vector<std::pair<std::string, std::vector<std::string>>> sets;
  sets.emplace_back("heldout", capped(joined_utterances(corpus.eval), a.max_utterances));
  if (lang == "en") {
    std::vector<std::string> tour_heldout, tour_author;
    for (const std::string& u : tour_utterances(a.script)) (held_out(u) ? tour_heldout : tour_author).push_back(u);
    sets.emplace_back("tour-heldout", tour_heldout);
    sets.emplace_back("tour-author", tour_author);
  }
  sets.emplace_back("author", capped(joined_utterances(corpus.train), a.max_utterances));
  return sets;
}

std::vector<WholeColumn> whole_columns(const SpeechEvalArgs& a, const std::string& lang, const Voice& voice, const TimingNetwork& net,
                                       const ThesisNetworks& thesis, const Corpus& corpus) {
  std::vector<WholeColumn> out;
  for (auto& [name, texts] : whole_sets(a, lang, corpus)) {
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

}  // namespace

int run_eval(const SpeechEvalArgs& a) {
  start_measuring();  // before this process synthesizes or phonemizes: every text is measured from a fresh state
  int status = 0;
  for (const std::string& lang : a.languages) {
    Corpus corpus = load_corpus(lang);
    for (const std::string& w : corpus.warnings) spdlog::warn("{}", w);
    if (corpus.eval.empty()) { status = 1; continue; }
    Voice voice;
    voice.name = default_voice(lang);
    if (a.measure_only) {  // fills --cache and evaluates nothing: no figure of the held-out side is seen
      std::string cache_error;
      measure_all_cached(capped(corpus.eval, a.max_sentences), voice, cache_file(a.cache_dir, voice.name, "eval"), {}, &cache_error);
      for (auto& [name, texts] : whole_sets(a, lang, corpus))
        measure_all_cached(texts, voice, cache_file(a.cache_dir, voice.name, ("whole-" + name).c_str()), {}, &cache_error);
      if (!cache_error.empty()) spdlog::warn("{}", cache_error);
      spdlog::info("{}: measured into {}", lang, a.cache_dir);
      continue;
    }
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

}  // namespace dubravka::app::speech_cli
