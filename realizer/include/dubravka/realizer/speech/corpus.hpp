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

}  // namespace dubravka::realizer::speech
