// The ASR's figures (asr/README.md): in-grammar sentence accuracy, yes/no from real speakers,
// out-of-grammar rejection, with confusion tables. Every utterance goes through the endpointer and
// the recognizer as in the kiosk. Usage: asr_eval [--quick] [--verbose] [--threads N]
#include <atomic>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>

#include "../../tests/asr/speech_corpus.hpp"
#include "dubravka/asr/audio.hpp"
#include "dubravka/asr/endpointer.hpp"
#include "dubravka/asr/recognizer.hpp"

using namespace dubravka;
using namespace dubravka::asr;
using namespace dubravka::asr::testing;

namespace {

struct Item {
  std::string set;        // which figure it counts for
  std::string label;      // voice / file
  std::string reference;  // expected text; "" = out of grammar
  std::string grammar;    // key into the grammar table
  Samples samples;
};

struct Outcome {
  bool recognized = false;
  std::string text;
  double llr = 0, worst = 0;
  std::string pass;
  int utterances = 0;
  std::vector<std::vector<DecodeAttempt>> attempts;  // per utterance
};

EndpointerOptions endpointer_options;

Outcome run(Recognizer& rec, const Samples& audio) {
  Endpointer ep(endpointer_options);
  const int c = ep.add_channel("m", "left");
  std::vector<Utterance> utts;
  auto take = [&](std::vector<EndpointEvent> ev) {
    for (auto& e : ev)
      if (e.utterance) utts.push_back(std::move(*e.utterance));
  };
  // `audio` already has its silence or background noise before and after the speech.
  for (std::size_t i = 0; i < audio.size(); i += 320) {
    const std::size_t n = std::min<std::size_t>(320, audio.size() - i);
    take(ep.push(c, TimePoint{} + Duration(static_cast<std::int64_t>(i) * 62500), std::span<const std::int16_t>(audio.data() + i, n)));
  }
  take(ep.flush());
  Outcome o;
  o.utterances = static_cast<int>(utts.size());
  for (auto& u : utts) {
    Decoded d = rec.decode(u.samples);
    o.attempts.push_back(d.attempts);
    o.llr = d.utterance_llr;
    o.worst = d.worst_word_llr;
    if (d.recognized) {
      o.recognized = true;
      o.text += (o.text.empty() ? "" : " ") + d.text;
      o.pass = d.pass;
    }
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false, verbose = false;
  std::string dump;  // every pass's scores, to tune the thresholds offline (tools/asr_sweep.py)
  RecognizerOptions ropts;
  int threads = 2;
  int stride = 1;                // every stride-th item only (quick tuning runs)
  std::string only;              // items of the sets whose name contains this only
  std::string save_audio;        // a folder: every selected item's audio as a WAV (to listen or decode alone)
  std::string label;             // items whose label contains this only (with DUBRAVKA_ASR_DEBUG=1: one item's passes)
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) quick = true;
    else if (!std::strcmp(argv[i], "--verbose")) verbose = true;
    else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) threads = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--wip") && i + 2 < argc) {
      ropts.sentence_wip = std::atof(argv[++i]);
      ropts.word_loop_wip = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--stride") && i + 1 < argc) stride = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--only") && i + 1 < argc) only = argv[++i];
    else if (!std::strcmp(argv[i], "--label") && i + 1 < argc) label = argv[++i];
    else if (!std::strcmp(argv[i], "--no-dither")) ropts.dither = false;
    else if (!std::strcmp(argv[i], "--save-audio") && i + 1 < argc) save_audio = argv[++i];
    else if (!std::strcmp(argv[i], "--start-db") && i + 1 < argc) endpointer_options.start_db = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--hold-db") && i + 1 < argc) endpointer_options.hold_db = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--min-speech") && i + 1 < argc) endpointer_options.min_speech = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--dump") && i + 1 < argc) {
      dump = argv[++i];
      ropts.try_every_pass = true;
    }
    else if (!std::strcmp(argv[i], "--max-llr") && i + 2 < argc) {
      ropts.max_utterance_llr = std::atof(argv[++i]);
      ropts.max_word_llr = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--max-whole-llr") && i + 1 < argc) {
      ropts.max_whole_llr = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--max-left-out") && i + 1 < argc) {
      ropts.max_speech_left_out = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--open-factor") && i + 1 < argc) ropts.open_factor = std::atof(argv[++i]);
    else {
      // An option misspelt, or one without its value, must not start a run of several minutes.
      std::fprintf(stderr,
                   "asr_eval: unknown option or missing value: %s\n"
                   "options: --quick --verbose --threads N --wip SENTENCE WORDLOOP --stride N --only SET --label TEXT\n"
                   "         --no-dither --save-audio DIR --start-db DB --hold-db DB --min-speech S --dump FILE\n"
                   "         --max-llr UTTERANCE WORD --max-whole-llr LLR --max-left-out S --open-factor F\n",
                   argv[i]);
      return 2;
    }
  }
  std::map<std::string, std::string> grammars;
  grammars["tour"] = tour_grammar();
  grammars["firsttime"] = firsttime_grammar();
  std::vector<Item> items;
  auto voices = tour_voices();
  if (quick) voices.resize(2);
  // In-grammar: every fixed question of the tour grammar, each voice, half of them with noise.
  unsigned seed = 1;
  for (auto& s : closed_sentences(grammars["tour"])) {
    for (std::size_t v = 0; v < voices.size(); ++v) {
      Samples a = speak(s, voices[v]);
      a = (v + seed) % 2 == 0 ? pad_in_noise(a, 0.6, 0.8, 20, seed) : pad(a, 0.6, 0.8);
      items.push_back({"in-grammar (espeak-ng)", describe(voices[v]) + ((v + seed) % 2 == 0 ? " +noise20" : ""), s, "tour", std::move(a)});
    }
    ++seed;
  }
  // The first-time question's answers.
  for (auto& s : std::vector<std::string>{"yes", "no", "not really", "it is", "i have been here before", "yeah"}) {
    for (std::size_t v = 0; v < voices.size(); ++v) {
      Samples a = speak(s, voices[v]);
      a = v % 2 == 1 ? pad_in_noise(a, 0.6, 0.8, 15, seed++) : pad(a, 0.6, 0.8);
      items.push_back({"answers (espeak-ng)", describe(voices[v]), s, "firsttime", std::move(a)});
    }
  }
  // Real yes/no, varied: level, noise, speed.
  for (auto& r : speech_command_words()) {
    const bool yesno = r.text == "yes" || r.text == "no";
    const std::string ref = yesno ? r.text : (r.text == "go" ? "go" : "");
    int variant = 0;
    for (double sp : {0.9, 1.0, 1.1})
      for (double gain : {0.0, -12.0})
        for (double snr : {99.0, 20.0, 10.0}) {
          Samples a = scale(speed(r.samples, sp), gain);
          a = snr < 90 ? pad_in_noise(a, 0.6, 0.8, snr, seed++) : pad(a, 0.6, 0.8);
          std::ostringstream l;
          l << r.name << " x" << sp << " " << gain << "dB" << (snr < 90 ? " snr" + std::to_string(static_cast<int>(snr)) : "");
          items.push_back({yesno ? "yes/no (real speakers)" : "other words (real)", l.str(), ref, "firsttime", std::move(a)});
          ++variant;
          if (quick && variant > 3) break;
        }
  }
  // Out of grammar, synthetic and real.
  for (auto& s : out_of_grammar_sentences())
    for (std::size_t v = 0; v < voices.size(); v += (quick ? 2 : 1)) {
      Samples a = speak(s, voices[v]);
      a = v % 2 == 1 ? pad_in_noise(a, 0.6, 0.8, 20, seed++) : pad(a, 0.6, 0.8);
      items.push_back({"out-of-grammar (espeak-ng)", describe(voices[v]) + ": " + s, "", "tour", std::move(a)});
    }
  for (auto set : {librispeech_clips(), rhasspy_clips(), pocketsphinx_librivox_clips()})
    for (auto& r : set) items.push_back({"out-of-grammar (real)", r.name + ": " + r.text, "", "tour", pad(r.samples, 0.6, 0.8)});
  // Real in-grammar: each recording set against a grammar of its own sentences.
  auto own = [&](const std::vector<Recording>& set, const std::string& key) {
    std::vector<std::string> sentences;
    for (auto& r : set) {
      std::string t;
      for (char c : r.text)
        if (c != '\'') t += c;
      sentences.push_back(r.text);
    }
    grammars[key] = sentence_grammar(sentences, key);
    for (auto& r : set) items.push_back({"in-grammar (real)", r.name, r.text, key, pad(r.samples, 0.6, 0.8)});
  };
  own(librispeech_clips(), "librispeech");
  own(pocketsphinx_librivox_clips(), "librivox");
  {
    auto cards = pocketsphinx_cards_clips();
    grammars["cards"] = read_text(pocketsphinx_testdata_dir() / "cards" / "cards.gram");
    for (auto& r : cards) items.push_back({"in-grammar (real)", r.name, r.text, "cards", pad(r.samples, 0.6, 0.8)});
  }

  if (stride > 1 || !only.empty() || !label.empty()) {
    std::vector<Item> kept;
    for (std::size_t i = 0; i < items.size(); ++i)
      if (i % static_cast<std::size_t>(stride) == 0 && items[i].set.find(only) != std::string::npos &&
          items[i].label.find(label) != std::string::npos)
        kept.push_back(std::move(items[i]));
    items = std::move(kept);
  }
  if (!save_audio.empty()) {
    std::filesystem::create_directories(save_audio);
    for (std::size_t i = 0; i < items.size(); ++i) {
      std::string name = items[i].label.substr(0, 60);
      for (char& ch : name)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      save_wav(std::filesystem::path(save_audio) / (std::to_string(i) + "_" + name + ".wav"), PcmAudio{16000, items[i].samples});
    }
  }
  std::vector<Outcome> outcomes(items.size());
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&] {
      Recognizer rec(ropts);
      std::string current;
      while (true) {
        const std::size_t i = next++;
        if (i >= items.size()) break;
        if (items[i].grammar != current) {
          RecognitionGrammar g;
          g.name = items[i].grammar;
          g.jsgf = grammars[items[i].grammar];
          rec.set_grammar(g);
          current = items[i].grammar;
        }
        outcomes[i] = run(rec, items[i].samples);
      }
    });
  for (auto& t : pool) t.join();

  if (!dump.empty()) {
    std::ofstream out(dump);
    for (std::size_t i = 0; i < items.size(); ++i) {
      out << items[i].set << '\t' << items[i].label << '\t' << items[i].reference << '\t' << items[i].grammar;
      for (auto& utt : outcomes[i].attempts) {
        out << '\t';
        for (auto& a : utt) out << a.pass << ':' << a.text << ':' << a.utterance_llr << ':' << a.worst_word_llr << ':' << a.whole_llr << ':' << a.speech_left_out << ';';
      }
      out << '\n';
    }
  }
  // Figures per set.
  std::map<std::string, std::array<int, 4>> table;  // correct, wrong text, unrecognized, total
  std::map<std::string, std::map<std::string, std::map<std::string, int>>> yesno;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const auto& it = items[i];
    const auto& o = outcomes[i];
    auto& row = table[it.set];
    ++row[3];
    // In the first-time state "yeah" is a yes for the dialogue (<srai>YES</srai>).
    const std::string text = it.grammar == "firsttime" && o.text == "yeah" ? "yes" : o.text;
    const bool correct = it.reference.empty() ? !o.recognized : (o.recognized && text == it.reference);
    if (!o.recognized) ++row[2];
    else if (correct) ++row[0];
    else ++row[1];
    if (it.grammar == "firsttime" && it.set != "answers (espeak-ng)") {
      const std::string truth = it.reference.empty() ? "other (oog)" : it.reference;
      const std::string said = !o.recognized ? "unrecognized" : (text == "yes" || text == "no" || text == "go" ? text : "other text");
      ++yesno[it.set][truth][said];
    }
    if (verbose || (!correct && !quick))
      std::cout << (correct ? "  ok  " : "  XX  ") << std::left << std::setw(26) << it.set << " " << std::setw(60) << it.label.substr(0, 60)
                << " ref=[" << it.reference << "] hyp=[" << (o.recognized ? o.text : "-") << "] " << o.pass << " llr=" << std::fixed
                << std::setprecision(1) << o.llr << " worst=" << o.worst << " utts=" << o.utterances << "\n";
  }
  std::cout << "\n| set | utterances | correct | wrong sentence | unrecognized | score |\n|---|---|---|---|---|---|\n";
  for (auto& [set, r] : table) {
    const bool oog = set.find("out-of-grammar") != std::string::npos;
    const int good = oog ? r[2] : r[0];
    std::cout << "| " << set << " | " << r[3] << " | " << (oog ? 0 : r[0]) << " | " << r[1] << " | " << r[2] << " | " << std::fixed
              << std::setprecision(1) << 100.0 * good / std::max(1, r[3]) << " % " << (oog ? "rejected" : "correct") << " |\n";
  }
  for (auto& [set, rows] : yesno) {
    std::cout << "\nConfusion, " << set << " (rows: said; columns: recognized as)\n| said | yes | no | go | other text | unrecognized |\n|---|---|---|---|---|---|\n";
    for (auto& [truth, cols] : rows) {
      std::cout << "| " << truth;
      for (auto c : {"yes", "no", "go", "other text", "unrecognized"}) std::cout << " | " << (cols.count(c) ? cols.at(c) : 0);
      std::cout << " |\n";
    }
  }
  return 0;
}
