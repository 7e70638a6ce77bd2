#pragma once
// The word-timing networks (issue 5, after thesis 3.3): predict each word's duration (its start to the
// next word's start, pauses included) from its letters, length, following punctuation and position,
// so that a gesture can be planned before the TTS says anything.
//
// TimingNetwork (ours): one small network for every word. Inputs: hashed letter 1- to 4-grams of the
// word with its boundaries, the whole word, the word with its punctuation and the words around it, and
// espeak-ng's own phonemes for the word as it reads the whole text (phonemize(): each phoneme with its
// stress in the clause, pairs, the whole string, the sounds from the last vowel on when a clause ends
// there, the edges next to the neighbours, espeak's pause before "and",
// "which"... inside a clause; numbers are read as espeak-ng says them), the punctuation as written (a sparse bag, an embedding sum,
// plus a direct additive weight per bucket), and dense features: length, vowel groups, digits,
// capitals, phoneme, vowel and stress counts, the punctuation after it, position in the sentence and in
// the clause, the clause's length and how it ends, the neighbours' lengths and edges. An utterance is
// read sentence by sentence (a sentence's last word knows whether another follows). Two hidden layers
// (ReLU), one output (seconds at the reference rate); other rates scale by a table measured at training
// time. Trained on each word's duration and on every onset of the sentence or utterance (the running
// sum, what a sync point needs), both with a Huber loss, so that small errors do not pile up and rare
// outliers do not dominate. Phonemizing (tens of us a word) is done once per utterance text; the
// prediction step itself (predict()) costs a few us a word.
//
// ThesisNetworks (baseline): the thesis's layout, a pair of two-layer sigmoid networks per word length
// 1..16 (plain words, words before punctuation), letter codes as inputs, 15 hidden units per letter.
//
// Both are trained on word durations measured from espeak-ng itself (measure()).
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <unordered_set>
#include <vector>

#include "dubravka/realizer/speech/tts.hpp"

namespace dubravka::realizer::speech {

// One measured utterance: tokens and their espeak start times.
struct Utterance {
  std::vector<std::string> words;
  std::vector<double> starts;  // seconds
  double end = 0;              // end of the audio
  double duration(std::size_t i) const { return (i + 1 < starts.size() ? starts[i + 1] : end) - starts[i]; }
};

// espeak-ng's word starts for `sentence`, said by a child forked from a helper process that never
// synthesizes (measure_process.cpp): every text starts from the same engine state, so what was measured
// before does not move the onsets. Throws std::runtime_error when the helper cannot run.
// The helper is forked on the first measure() (or start_measuring()) and keeps this process's espeak-ng
// state of that moment: start it before synthesizing or phonemizing anything (the commands do), so that
// its state is a fresh process's (measured onsets then equal `dubravka speech say`'s).
Utterance measure(const std::string& sentence, const Voice& voice);
void start_measuring();
// The same said in this process: the onsets follow what this process synthesized before (espeak-ng 1.51
// carries its state from one text to the next), as the kiosk's own speech does.
Utterance measure_here(const std::string& sentence, const Voice& voice);

using Progress = std::function<void(std::size_t done, std::size_t total, const std::string& what)>;

std::vector<Utterance> measure_all(const std::vector<std::string>& sentences, const Voice& voice, const Progress& progress = {});

// Measurements kept on disk (train-timing/eval-timing --cache): a header line (kUtteranceCacheHeader;
// files without it, measured in one process before, are measured again), then one tab-separated line
// per sentence.
inline constexpr const char* kUtteranceCacheHeader = "# dubravka measured utterances 2: each from a fresh espeak-ng state";
bool save_utterances(const std::filesystem::path& file, const std::vector<std::string>& sentences,
                     const std::vector<Utterance>& data, std::string* error = nullptr);
// The stored measurements when `file` holds exactly `sentences` (in order); nothing otherwise.
std::optional<std::vector<Utterance>> load_utterances(const std::filesystem::path& file, const std::vector<std::string>& sentences);
// measure_all() through the cache file (none when `cache` is empty): read when it matches, else measured and written.
std::vector<Utterance> measure_all_cached(const std::vector<std::string>& sentences, const Voice& voice,
                                          const std::filesystem::path& cache, const Progress& progress = {},
                                          std::string* error = nullptr);

// Shared interface of the two predictors.
class DurationModel {
 public:
  virtual ~DurationModel() = default;
  // Durations (seconds) of every token at `rate` words per minute.
  virtual std::vector<double> durations(const std::vector<std::string>& words, int rate) const = 0;
  // Start of every token and the end of the utterance (what the planner needs).
  std::vector<double> starts(const std::vector<std::string>& words, int rate, double* end = nullptr) const;
};

struct TrainOptions {
  int epochs = 16;
  double learning_rate = 0.002;
  std::uint32_t seed = 1;
  int hidden1 = 64, hidden2 = 32;
  double onset_weight = 2.0;  // weight of the running-sum (onset) errors against the word durations' own
  double huber = 0.05;        // seconds: errors above this count linearly
  // 6: the committed networks' inputs; 7: also espeak-ng's measured lengths on clause-final words
  // (TimingNetwork::Lengths), an experiment: 92.71 % against 92.69 % on train-timing --validate, no gain.
  int version = 6;
  // false leaves out a clause's last word's identity inputs (the word, with its punctuation, its
  // neighbours, its whole phoneme string), so that it leans on its rhyme, phonemes and letters (v8 files).
  bool identity_on_final = true;
  // Networks trained independently (seeds seed, seed + 1, ...) on the same data; their outputs are
  // averaged, which lowers the spread on unseen words (v8 files when more than one).
  int members = 1;
};

// Duration ratio against the reference rate (175 wpm), measured at a few rates and interpolated.
struct RateTable {
  std::vector<std::pair<int, double>> points;  // (rate, factor), rising rates; empty: 1 everywhere
  double factor(int rate) const;
};

class TimingNetwork final : public DurationModel {
 public:
  static constexpr int kBuckets = 16384;  // hashed sparse features
  static constexpr int kDense = 68;       // dense features (v6 networks: the first 60)
  static constexpr int kDenseV6 = 60;
  static constexpr int kReferenceRate = 175;

  TimingNetwork() = default;

  // Phonemizes the words with espeak-ng (phonemize()), then predict().
  std::vector<double> durations(const std::vector<std::string>& words, int rate) const override;
  // espeak-ng's phonemes of each word as it reads the whole text, in the network's voice, with its pauses
  // inside clauses (phonemes_in_context()): the slow part, done once per utterance text.
  std::vector<std::string> phonemize(const std::vector<std::string>& words) const;
  // The prediction step: durations from the words and their phonemes (phonemize()), the utterance read
  // sentence by sentence.
  std::vector<double> predict(const std::vector<std::string>& words, const std::vector<std::string>& phonemes, int rate) const;
  double duration(const std::vector<std::string>& words, std::size_t i) const;  // at the reference rate

  // `data` holds single sentences and whole utterances alike (onsets are learned over each item).
  void train(const std::vector<Utterance>& data, const TrainOptions& options = {}, const Progress& progress = {});
  // Mean absolute duration error (seconds) on `data`.
  double mean_error(const std::vector<Utterance>& data) const;

  bool save(const std::filesystem::path& file, std::string* error = nullptr) const;
  bool load(const std::filesystem::path& file, std::string* error = nullptr);
  bool trained() const { return !members_.empty(); }
  int version() const { return version_; }

  std::string voice;  // the voice it was trained for (and phonemizes with)
  RateTable rates;

  // espeak-ng's own lengths, measured by saying sentences (measure_lengths(), timing_lengths.cpp): each
  // vowel's mean length where no pause follows it, and the pause after each punctuation mark. espeak-ng
  // lengthens a clause's last syllable from its vowel's table length and the pause after it; v7 networks
  // read both on a clause's last word (and every word its vowels' lengths summed). Kept in the weights file.
  struct Lengths {
    std::vector<std::pair<std::uint32_t, float>> vowels;  // Phoneme::code, seconds; sorted by code
    std::array<float, 6> pauses{};                        // seconds after , ; : . ? ! (kPauseMarks)
    static constexpr const char* kPauseMarks = ",;:.?!";
    float vowel(std::uint32_t code) const;                // 0 when never measured
    float pause(char mark) const;                         // 0 for other characters
    bool empty() const { return vowels.empty(); }
  };
  Lengths lengths;  // set before train() for version 7
  // Says up to `max_sentences` of `sentences` in this process, each with the one after it (in `voice` at
  // the reference rate), and averages espeak-ng's phoneme events.
  static Lengths measure_lengths(const std::vector<std::string>& sentences, const std::string& voice, std::size_t max_sentences = 400);

  struct Features {
    std::array<std::uint16_t, 160> sparse{};
    int n_sparse = 0;
    std::array<float, kDense> dense{};
  };
  // One phoneme of espeak-ng's mnemonics: its code (the mnemonic hashed), stress 0 none, 1 secondary,
  // 2 primary; whether it is a vowel; `word` counts the spoken words before it inside the token.
  struct Phoneme {
    std::uint32_t code = 0;
    int stress = 0;
    bool vowel = false, long_vowel = false;
    int word = 0;
  };
  static std::vector<Phoneme> parse_phonemes(const std::string& mnemonics);
  // Each token's part of espeak-ng's reading of the whole text (Tts::phoneme_stream), found by aligning
  // it with the tokens read alone (Tts::phonemes); "_#" after a token for each pause espeak makes before
  // the next one inside a clause. Same format as `alone`, which it gives back if nothing aligns.
  static std::vector<std::string> phonemes_in_context(const std::vector<std::string>& alone, const std::string& stream);
  static int pauses_after(const std::string& mnemonics);  // the "_#" marks
  // The letters, punctuation and phonemes of every word of a sentence, found once for all its words.
  // `first` / `followed`: the sentence starts the utterance / another sentence follows it.
  struct Sentence {
    Sentence(const std::vector<std::string>& words, const std::vector<std::string>& phonemes, bool first = true, bool followed = false);
    const std::vector<std::string>& words;
    bool first = true, followed = false;
    std::vector<std::vector<std::uint32_t>> letters;  // code points of core_word()
    std::vector<int> punct;                           // punctuation_class()
    std::vector<std::vector<Phoneme>> phonemes;       // parse_phonemes()
    std::vector<int> pauses;                          // pauses_after()
    // The first word's phonemes of the sentence that follows (when `followed`): espeak's pause and the
    // sentence's last word lead into its first sound (a voiceless stop ~35 ms later than a voiced one).
    std::vector<Phoneme> following;
    const Lengths* lengths = nullptr;  // v7 inputs when set
    bool identity_on_final = true;     // TrainOptions::identity_on_final
  };
  static Features features(const Sentence& sentence, std::size_t i);
  // An utterance's sentences (as espeak-ng ends them: . ? ! but not after "Mr." or a single capital, nor
  // a full stop before a lower-case word):
  // the index of each sentence's first word, and the words' count at the end.
  static std::vector<std::size_t> sentence_starts(const std::vector<std::string>& words);
  // The features of every word of an utterance, read sentence by sentence.
  // With `lengths` (v7), a clause's last word also reads espeak-ng's measured lengths.
  static std::vector<Features> utterance_features(const std::vector<std::string>& words, const std::vector<std::string>& phonemes,
                                                  const Lengths* lengths = nullptr, bool identity_on_final = true);

 private:
  // One network: v6-v7 files hold one, v8 files one or more (their clamped outputs averaged).
  struct Layers {
    int h1 = 0, h2 = 0;
    std::vector<float> embed;  // kBuckets x h1
    std::vector<float> lin;    // kBuckets: a direct additive path (a duration per phoneme, letter group...)
    std::vector<float> dense;  // kDense x h1
    std::vector<float> b1;     // h1
    std::vector<float> w2;     // h1 x h2
    std::vector<float> b2;     // h2
    std::vector<float> w3;     // h2
    float b3 = 0;
    float forward(const Features& f, std::vector<float>* a1, std::vector<float>* a2) const;
  };
  struct Measured;  // one training item's features and durations (timing_training.cpp)
  static void train_member(Layers& n, const std::vector<Measured>& data, int dense_inputs, const TrainOptions& o,
                           std::uint32_t seed, const std::string& what, const Progress& progress);
  std::vector<Features> features_of(const std::vector<std::string>& words, const std::vector<std::string>& phonemes) const {
    return utterance_features(words, phonemes, version_ >= 7 && version_ < 8 ? &lengths : nullptr, identity_on_final_);
  }
  bool identity_on_final_ = true;
  int version_ = 6;
  std::vector<Layers> members_;
};

class ThesisNetworks final : public DurationModel {
 public:
  static constexpr int kMaxLength = 16;
  static constexpr double kMaxDuration = 1.5;  // seconds: the output 0..1 scales to this

  std::vector<double> durations(const std::vector<std::string>& words, int rate) const override;
  double duration(const std::string& word) const;

  void train(const std::vector<Utterance>& data, int epochs = 60, std::uint32_t seed = 1, const Progress& progress = {});
  bool save(const std::filesystem::path& file, std::string* error = nullptr) const;
  bool load(const std::filesystem::path& file, std::string* error = nullptr);
  bool trained() const { return !nets_.empty(); }

  std::string voice;
  RateTable rates;

 private:
  struct Net {
    int inputs = 0, hidden = 0;
    std::vector<float> w1, b1, w2;  // hidden x inputs, hidden, hidden
    float b2 = 0;
    float run(const std::vector<float>& x, std::vector<float>* h = nullptr) const;
  };
  std::vector<Net> nets_;  // [2 * (length - 1) + punct]
};

// Letters of a token, lower-cased, without surrounding punctuation (UTF-8 kept).
std::string core_word(const std::string& token);
// 0 none, 1 , ; :  2 .  3 ?  4 !  5 other (dash, quote, ...): what follows the word's letters.
int punctuation_class(const std::string& token);

RateTable measure_rates(const std::vector<std::string>& sentences, const Voice& voice, const Progress& progress = {});

// Thesis Table 1: sync words about `interval` seconds after the utterance start.
struct TimingEval {
  double interval = 0.5;
  std::size_t handled = 0;
  double within80 = 0, within40 = 0, within10 = 0;  // shares 0..1
  double largest = 0, smallest = 0, mean = 0;       // seconds
};
TimingEval evaluate(const DurationModel& model, const std::vector<Utterance>& data, double interval, int rate);

// One word's onset error in a whole utterance (for the worst-case listing).
struct WordError {
  std::string word;
  std::size_t utterance = 0, index = 0;  // which utterance of the data, which word of it
  double actual = 0, predicted = 0;      // onsets, seconds from the utterance start
};
// Whole utterances: every word but the first (whose onset is 0 on both sides), its predicted onset being
// the sum of the predicted durations of all the words before it in the utterance, sentence pauses
// included. `interval` is 0 in the result. With `worst`, the largest errors, largest first.
TimingEval evaluate_whole(const DurationModel& model, const std::vector<Utterance>& data, int rate,
                          std::vector<WordError>* worst = nullptr, std::size_t keep = 10);

// The validation part of the training side (train-timing --validate): every tenth of `joined` (utterances
// joined_utterances() made from `sentences`, in order) and the sentences each was joined from, as texts.
// Settings are chosen on it with it left out of training; the held-out side is only measured.
std::unordered_set<std::string> validation_texts(const std::vector<std::string>& sentences, const std::vector<std::string>& joined);

// The weights for a voice: assets/timing/<voice>.net (ours) and <voice>.thesis.net.
std::filesystem::path timing_weights_path(const std::string& voice, bool thesis = false);

}  // namespace dubravka::realizer::speech
