#pragma once
// Text corpora for training and evaluating the word-timing networks, read from Debian packages:
// English from `fortunes` (/usr/share/games/fortunes/*.u8), Croatian from the hr message catalogues
// of installed packages (/usr/share/locale/hr/LC_MESSAGES/*.mo, read directly: no gettext tools).
// Sentences are cleaned (no format specifiers, markup, accelerators), 4..40 words, de-duplicated,
// and split by a hash of their text: about one in ten is held out for evaluation, whatever the order
// or the amount of text found, so training and evaluation sentences never overlap.
#include <filesystem>
#include <string>
#include <vector>

namespace dubravka::realizer::speech {

struct Corpus {
  std::vector<std::string> train;
  std::vector<std::string> eval;
  std::vector<std::string> sources;  // files read
  std::vector<std::string> warnings;
};

inline constexpr const char* kFortunesDir = "/usr/share/games/fortunes";
inline constexpr const char* kCroatianCatalogues = "/usr/share/locale/hr/LC_MESSAGES";

// Sentences from fortune files: cookies are separated by lines holding "%".
std::vector<std::string> fortune_sentences(const std::filesystem::path& dir = kFortunesDir);
// Translated strings (msgstr) of every .mo catalogue in `dir`.
std::vector<std::string> catalogue_sentences(const std::filesystem::path& dir = kCroatianCatalogues);
// msgstr texts of one .mo file (empty, with `error` set, when it is not one).
std::vector<std::string> read_mo(const std::filesystem::path& file, std::string* error = nullptr);

// Splits text into sentences and keeps the clean ones.
std::vector<std::string> sentences_of(const std::string& text);
bool held_out(const std::string& sentence);  // the evaluation side of the split
Corpus split_corpus(std::vector<std::string> sentences);

// "en": fortunes; "hr": the Croatian catalogues.
Corpus load_corpus(const std::string& language);

// Whole utterances (several sentences, what the agent says in one go) for the whole-utterance measure.
// Consecutive sentences of `sentences` joined into utterances of two or more sentences and at most
// `max_words` words (a sentence longer than that on its own is left out). Built from one side of the
// sentence split only, an utterance never mixes training and held-out sentences.
std::vector<std::string> joined_utterances(const std::vector<std::string>& sentences, std::size_t max_words = 30);

// The agent's utterances in a dialogue script (AIML, scripts/README.md): the fixed text of every
// <template>, with <bot name> filled in from <d:bot>, leaving out BML, effects and the parts that depend
// on the dialogue (srai, star, get, condition, random); only those of two or more sentences, each once.
// Empty with `error` set when the file cannot be read or is not XML.
std::vector<std::string> script_utterances(const std::filesystem::path& script, std::string* error = nullptr);
inline constexpr const char* kTourScript = "scripts/dubrovnik.aiml";  // relative to the project folder

}  // namespace dubravka::realizer::speech
