// Measured utterances on disk, so that training experiments need not synthesize the corpus again.
// A header line, then one line per sentence, tab-separated: the sentence, the audio end, then word and
// start pairs.
#include <fstream>
#include <sstream>

#include "dubravka/realizer/speech/word_timing.hpp"

namespace dubravka::realizer::speech {
namespace {

std::vector<std::string> split_tabs(const std::string& line) {
  std::vector<std::string> out;
  std::size_t from = 0;
  for (std::size_t i = 0; i <= line.size(); ++i)
    if (i == line.size() || line[i] == '\t') out.push_back(line.substr(from, i - from)), from = i + 1;
  return out;
}

bool to_double(const std::string& s, double* v) {
  std::istringstream in(s);
  in.imbue(std::locale::classic());
  return static_cast<bool>(in >> *v) && in.eof();
}

}  // namespace

bool save_utterances(const std::filesystem::path& file, const std::vector<std::string>& sentences,
                     const std::vector<Utterance>& data, std::string* error) {
  std::error_code ec;
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
  std::ofstream out(file, std::ios::trunc);
  out.imbue(std::locale::classic());
  out.precision(17);  // exact round trip: a run from the cache equals one from espeak-ng
  out << kUtteranceCacheHeader << '\n';
  for (std::size_t k = 0; k < data.size() && k < sentences.size(); ++k) {
    const Utterance& u = data[k];
    out << sentences[k] << '\t' << u.end;
    for (std::size_t i = 0; i < u.words.size(); ++i) out << '\t' << u.words[i] << '\t' << u.starts[i];
    out << '\n';
  }
  out.flush();
  if (!out) {
    if (error) *error = "cannot write " + file.string();
    return false;
  }
  return true;
}

std::optional<std::vector<Utterance>> load_utterances(const std::filesystem::path& file, const std::vector<std::string>& sentences) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  std::vector<Utterance> data;
  std::string line;
  if (!std::getline(in, line) || line != kUtteranceCacheHeader) return std::nullopt;
  while (std::getline(in, line)) {
    std::vector<std::string> f = split_tabs(line);
    if (data.size() >= sentences.size() || f.size() < 2 || f.size() % 2 != 0 || f[0] != sentences[data.size()]) return std::nullopt;
    Utterance u;
    if (!to_double(f[1], &u.end)) return std::nullopt;
    for (std::size_t i = 2; i + 1 < f.size(); i += 2) {
      double start = 0;
      if (!to_double(f[i + 1], &start)) return std::nullopt;
      u.words.push_back(f[i]);
      u.starts.push_back(start);
    }
    data.push_back(std::move(u));
  }
  if (data.size() != sentences.size()) return std::nullopt;
  return data;
}

std::vector<Utterance> measure_all_cached(const std::vector<std::string>& sentences, const Voice& voice,
                                          const std::filesystem::path& cache, const Progress& progress, std::string* error) {
  std::optional<std::vector<Utterance>> stored = cache.empty() ? std::nullopt : load_utterances(cache, sentences);
  std::vector<Utterance> all;
  if (stored) {
    all = std::move(*stored);
  } else {
    all.reserve(sentences.size());
    for (std::size_t i = 0; i < sentences.size(); ++i) {
      all.push_back(measure(sentences[i], voice));
      if (progress && (i % 64 == 0 || i + 1 == sentences.size())) progress(i + 1, sentences.size(), "measuring " + voice.name);
    }
    if (!cache.empty()) save_utterances(cache, sentences, all, error);
  }
  std::vector<Utterance> out;
  for (Utterance& u : all)
    if (!u.words.empty() && u.end > 0) out.push_back(std::move(u));
  return out;
}

}  // namespace dubravka::realizer::speech
