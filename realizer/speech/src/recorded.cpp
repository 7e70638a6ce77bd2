#include "dubravka/realizer/speech/recorded.hpp"

#include <pocketsphinx.h>
#include <sphinxbase/ckd_alloc.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <mutex>
#include <sstream>

#include "dubravka/realizer/speech/word_timing.hpp"

namespace dubravka::realizer::speech {
namespace {

std::mutex& decoder_mutex() {
  static std::mutex m;
  return m;
}

struct Decoder {
  ps_decoder_t* ps = nullptr;
  cmd_ln_t* config = nullptr;
  std::string error;
  explicit Decoder(const AlignerModel& m) {
    std::error_code ec;
    if (!std::filesystem::exists(m.hmm, ec) || !std::filesystem::exists(m.dict, ec)) {
      error = "pocketsphinx model not found at " + m.hmm.string() + " (install pocketsphinx-en-us)";
      return;
    }
    config = cmd_ln_init(nullptr, ps_args(), TRUE, "-hmm", m.hmm.c_str(), "-dict", m.dict.c_str(), "-logfn", "/dev/null",
                         "-samprate", "16000", "-bestpath", "no", nullptr);
    if (config) ps = ps_init(config);
    if (!ps) error = "pocketsphinx could not start";
  }
  ~Decoder() {
    if (ps) ps_free(ps);
    if (config) cmd_ln_free_r(config);
  }
};

Decoder& decoder(const AlignerModel& m) {
  static Decoder d(m);
  return d;
}

// "Hello," -> "hello"; apostrophes kept (cmudict has "don't").
std::string dict_word(const std::string& token) {
  std::string out;
  for (char c : core_word(token)) out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// A dictionary word made of silence only, required between sentences.
constexpr const char* kPauseWord = "dubravka_pause";

bool ends_sentence(const std::string& token) {
  std::size_t b = token.find_last_not_of("\"')]");
  return b != std::string::npos && std::string_view(".?!").find(token[b]) != std::string_view::npos;
}

bool is_vowel_phone(const std::string& p) {
  return !p.empty() && std::string_view("AEIOU").find(p[0]) != std::string_view::npos;
}

}  // namespace

Alignment align_audio(const AudioBuffer& audio, const std::vector<std::string>& words, const AlignerModel& model) {
  Alignment out;
  for (const std::string& w : words) out.words.push_back({w, 0, 0, false});
  std::lock_guard lock(decoder_mutex());
  Decoder& d = decoder(model);
  if (!d.ps) {
    out.warnings.push_back(d.error);
    return out;
  }
  // The grammar: exactly these words, in order (words the dictionary lacks are left out).
  std::vector<std::size_t> in_grammar;
  std::string rule;
  std::map<std::size_t, std::vector<std::string>> pron;
  if (char* known = ps_lookup_word(d.ps, kPauseWord)) ckd_free(known);
  else ps_add_word(d.ps, kPauseWord, "SIL", FALSE);
  for (std::size_t i = 0; i < words.size(); ++i) {
    std::string w = dict_word(words[i]);
    if (w.empty()) continue;
    char* p = ps_lookup_word(d.ps, w.c_str());
    if (!p) {
      out.warnings.push_back("'" + words[i] + "' is not in the pronunciation dictionary: its time is interpolated");
      continue;
    }
    std::istringstream phones(p);
    ckd_free(p);
    for (std::string ph; phones >> ph;) pron[i].push_back(ph);
    in_grammar.push_back(i);
    rule += " " + w;
    // A sentence end is a pause: without it in the grammar the decoder may pull the next sentence's
    // first word back before the silence (a short "the" at the end of the previous word, 330 ms early).
    if (ends_sentence(words[i]) && i + 1 < words.size()) rule += std::string(" ") + kPauseWord;
  }
  AudioBuffer pcm = resample(audio, 16000);
  if (!in_grammar.empty()) {
    std::string jsgf = "#JSGF V1.0;\ngrammar align;\npublic <utt> =" + rule + " ;\n";
    if (ps_set_jsgf_string(d.ps, "align", jsgf.c_str()) < 0 || ps_set_search(d.ps, "align") < 0) {
      out.warnings.push_back("pocketsphinx did not accept the alignment grammar");
    } else {
      ps_start_utt(d.ps);
      ps_process_raw(d.ps, pcm.samples.data(), pcm.samples.size(), FALSE, TRUE);
      ps_end_utt(d.ps);
      std::size_t next = 0;
      int frame_rate = cmd_ln_int32_r(d.config, "-frate");
      if (frame_rate <= 0) frame_rate = 100;
      for (ps_seg_t* seg = ps_seg_iter(d.ps); seg; seg = ps_seg_next(seg)) {
        std::string w = ps_seg_word(seg);
        if (w.empty() || w[0] == '<' || w[0] == '[' || w == "(NULL)" || w == kPauseWord) continue;
        w = w.substr(0, w.find('('));
        int sf = 0, ef = 0;
        ps_seg_frames(seg, &sf, &ef);
        while (next < in_grammar.size() && dict_word(words[in_grammar[next]]) != w) ++next;
        if (next == in_grammar.size()) break;
        AlignedWord& aw = out.words[in_grammar[next]];
        aw.start = static_cast<double>(sf) / frame_rate;
        aw.end = static_cast<double>(ef + 1) / frame_rate;
        aw.aligned = true;
        ++next;
      }
      out.ok = next > 0;
      if (!out.ok) out.warnings.push_back("the recording does not match its text: word times are spread evenly");
    }
  }
  // Words without a time: between their aligned neighbours (or spread over the audio).
  double total = audio.duration();
  for (std::size_t i = 0; i < out.words.size(); ++i) {
    if (out.words[i].aligned) continue;
    std::size_t j = i;
    while (j < out.words.size() && !out.words[j].aligned) ++j;
    double from = i > 0 ? out.words[i - 1].end : 0, to = j < out.words.size() ? out.words[j].start : total;
    double step = (to - from) / static_cast<double>(j - i);
    for (std::size_t k = i; k < j; ++k) out.words[k].start = from + step * static_cast<double>(k - i), out.words[k].end = out.words[k].start + step;
    i = j;
  }
  // Phones: the pronunciation spread over the word, vowels taking half again as long.
  for (std::size_t i = 0; i < out.words.size(); ++i) {
    auto it = pron.find(i);
    if (it == pron.end()) continue;
    double units = 0;
    for (const std::string& ph : it->second) units += is_vowel_phone(ph) ? 1.5 : 1.0;
    double t = out.words[i].start, span = out.words[i].end - out.words[i].start;
    for (const std::string& ph : it->second) {
      double dur = span * (is_vowel_phone(ph) ? 1.5 : 1.0) / units;
      out.phones.push_back({ph, t, t + dur});
      t += dur;
    }
  }
  return out;
}

RecordedSpeech load_recorded_speech(const std::filesystem::path& file, const std::vector<std::string>& words, const AlignerModel& model) {
  RecordedSpeech r;
  std::string error;
  std::optional<AudioBuffer> audio = read_wav(file, &error);
  if (!audio) {
    r.warnings.push_back(error + ": the speech is silent");
    return r;
  }
  r.audio = std::move(*audio);
  r.alignment = align_audio(r.audio, words, model);
  r.warnings.insert(r.warnings.end(), r.alignment.warnings.begin(), r.alignment.warnings.end());
  r.lips = LipSync::from_phones(r.alignment.phones, r.audio.samples, r.audio.sample_rate);
  r.ok = true;
  return r;
}

}  // namespace dubravka::realizer::speech
