// Synthesis with its events: samples, word and mark onsets, words espeak-ng says as one (Tts::run).
#include "dubravka/realizer/speech/tts.hpp"

#include <espeak-ng/speak_lib.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <mutex>

#include "tts_detail.hpp"

namespace dubravka::realizer::speech {

using tts_detail::engine_mutex;

namespace {

// What the synthesis callback fills; only touched under engine_mutex().
struct Collect {
  std::vector<std::int16_t>* samples = nullptr;
  std::vector<espeak_EVENT> events;
  std::vector<std::string> mark_names;  // copies: the event's pointer dies with the call
  const AudioChunk* chunk = nullptr;
  bool stopped = false;
};
Collect* g_collect = nullptr;

}  // namespace

int tts_detail::synth_callback(short* wav, int count, espeak_EVENT* events) {
  Collect* c = g_collect;
  if (!c) return 1;
  for (espeak_EVENT* e = events; e && e->type != espeakEVENT_LIST_TERMINATED; ++e) {
    c->events.push_back(*e);
    if (e->type == espeakEVENT_MARK) {
      c->mark_names.emplace_back(e->id.name ? e->id.name : "");
      c->events.back().id.number = static_cast<int>(c->mark_names.size() - 1);
    }
  }
  if (wav && count > 0) {
    c->samples->insert(c->samples->end(), wav, wav + count);
    if (c->chunk && *c->chunk && !(*c->chunk)(wav, static_cast<std::size_t>(count))) {
      c->stopped = true;
      return 1;
    }
  }
  return c->stopped ? 1 : 0;
}

namespace {

// Token whose text holds code point `pos` (1-based, as espeak counts).
int token_at(const std::vector<std::size_t>& offsets, int pos) {
  if (offsets.empty()) return -1;
  std::size_t p0 = pos > 0 ? static_cast<std::size_t>(pos - 1) : 0;
  auto it = std::upper_bound(offsets.begin(), offsets.end(), p0);
  if (it == offsets.begin()) return 0;
  return static_cast<int>(it - offsets.begin()) - 1;
}

// espeak says some pairs as one word ("on the", "of the") and gives the second no word event. For each
// such token with letters: the number of phonemes it has alone (espeak's own text-to-phoneme), so that
// its onset can be found inside the merged word; 0 for the others. Called with the engine locked.
std::vector<int> count_merged_phonemes(const std::vector<std::string>& tokens, const std::vector<std::size_t>& offsets,
                                       const std::vector<espeak_EVENT>& events) {
  std::vector<int> counts(tokens.size(), 0);
  std::vector<char> has_event(tokens.size(), 0);
  for (const espeak_EVENT& e : events)
    if (e.type == espeakEVENT_WORD)
      if (int t = token_at(offsets, e.text_position); t >= 0) has_event[static_cast<std::size_t>(t)] = 1;
  for (std::size_t i = 1; i < tokens.size(); ++i) {
    if (has_event[i] || !has_event[i - 1]) continue;
    const std::string& token = tokens[i];
    if (std::none_of(token.begin(), token.end(), [](char c) { return std::isalpha(static_cast<unsigned char>(c)); })) continue;
    const void* text = token.c_str();
    const char* phonemes = espeak_TextToPhonemes(&text, espeakCHARS_UTF8, '|' << 8);
    if (!phonemes || !*phonemes) continue;
    counts[i] = 1 + static_cast<int>(std::count(phonemes, phonemes + std::strlen(phonemes), '|'));
  }
  return counts;
}

// The merged token starts at its own first phoneme: the last `count` phonemes of the previous word.
void split_merged_words(Synthesis& out, const std::vector<int>& counts) {
  for (std::size_t i = 1; i < counts.size() && i < out.words.size(); ++i) {
    if (counts[i] <= 0 || out.words[i].spoken || !out.words[i - 1].spoken) continue;
    std::vector<std::size_t> own;  // phonemes espeak gave the previous (merged) word
    for (std::size_t k = 0; k < out.phonemes.size(); ++k)
      if (out.phonemes[k].word == static_cast<int>(i - 1) && out.phonemes[k].name != ";") own.push_back(k);
    auto n = static_cast<std::size_t>(counts[i]);
    if (own.size() <= n) continue;
    for (std::size_t k = own.size() - n; k < own.size(); ++k) out.phonemes[own[k]].word = static_cast<int>(i);
    out.words[i].spoken = true;
    out.words[i].start = out.phonemes[own[own.size() - n]].start;
  }
}

}  // namespace

Synthesis Tts::run(const Piece& piece, const Voice& voice, const AudioChunk& chunk) {
  Synthesis out;
  out.sample_rate = sample_rate_ > 0 ? sample_rate_ : 22050;
  out.words.resize(piece.tokens.size());
  for (std::size_t i = 0; i < piece.tokens.size(); ++i) {
    out.words[i].token = i;
    out.words[i].text = piece.tokens[i];
    out.words[i].spoken = false;
  }
  if (!available()) {
    out.warnings.push_back(init_error_);
    out.error = init_error_;
    return out;
  }
  Collect collect;
  std::vector<int> merged_phonemes;
  collect.samples = &out.samples;
  collect.chunk = &chunk;
  {
    std::lock_guard lock(engine_mutex());
    if (!apply_voice(voice, out)) {
      out.error = out.warnings.back();
      return out;
    }
    g_collect = &collect;
    unsigned flags = espeakCHARS_UTF8 | (piece.ssml ? espeakSSML : 0);
    espeak_ERROR err = piece.text.empty() ? EE_OK
                                          : espeak_Synth(piece.text.c_str(), piece.text.size() + 1, 0, POS_CHARACTER, 0,
                                                         flags, nullptr, nullptr);
    g_collect = nullptr;
    if (err != EE_OK) {
      out.error = "espeak-ng synthesis failed (error " + std::to_string(static_cast<int>(err)) + ")";
      out.warnings.push_back(out.error);
    }
    merged_phonemes = count_merged_phonemes(piece.tokens, piece.token_offsets, collect.events);
  }
  if (collect.stopped) {
    out.warnings.push_back("synthesis stopped by the audio consumer");
    if (out.error.empty()) out.error = out.warnings.back();
  }

  const double sr = out.sample_rate;
  auto when = [&](const espeak_EVENT& e) { return e.sample > 0 ? e.sample / sr : e.audio_position / 1000.0; };
  int word = -1;
  // Linked words: espeak puts the word event where the previous word's last consonant starts when it
  // moves that consonant into this word ("town are"), or before a linking glottal ";" ("the old").
  // The word is heard from its own first sound; stops keep the event (their closure starts there).
  bool awaiting_first = false, linked = false;
  double last_phoneme = -1;
  std::vector<std::pair<std::size_t, double>> mark_events;  // index into collect.mark_names, time
  for (const espeak_EVENT& e : collect.events) {
    switch (e.type) {
      case espeakEVENT_WORD: {
        int t = token_at(piece.token_offsets, e.text_position);
        if (t < 0) break;
        SynthWord& w = out.words[static_cast<std::size_t>(t)];
        if (!w.spoken) {
          w.spoken = true;
          w.start = when(e);
          awaiting_first = true;
          linked = std::fabs(last_phoneme - w.start) < 0.001;
        }
        word = t;
        break;
      }
      case espeakEVENT_PHONEME: {
        std::string name(e.id.string, strnlen(e.id.string, sizeof e.id.string));
        bool pause = !name.empty() && name[0] == '_';
        out.phonemes.push_back({name, when(e), when(e), pause ? -1 : word});
        last_phoneme = when(e);
        if (awaiting_first && word >= 0 && !pause) {
          if (name == ";") {
            linked = true;
          } else {
            if (linked) out.words[static_cast<std::size_t>(word)].start = when(e);
            awaiting_first = false;
          }
        }
        break;
      }
      case espeakEVENT_SENTENCE: out.sentence_starts.push_back(when(e)); break;
      case espeakEVENT_MARK: mark_events.emplace_back(static_cast<std::size_t>(e.id.number), e.audio_position / 1000.0); break;
      default: break;
    }
  }
  const double total = out.duration();
  for (std::size_t i = 0; i < out.phonemes.size(); ++i)
    out.phonemes[i].end = i + 1 < out.phonemes.size() ? out.phonemes[i + 1].start : total;
  split_merged_words(out, merged_phonemes);
  // Unspoken tokens take the next spoken token's start; ends from the phonemes.
  double next_start = total;
  for (std::size_t i = out.words.size(); i-- > 0;) {
    SynthWord& w = out.words[i];
    if (!w.spoken) w.start = w.end = next_start;
    else w.end = next_start;
    next_start = w.start;
  }
  for (std::size_t i = 0; i < out.words.size(); ++i) {
    if (!out.words[i].spoken) continue;
    double last_end = -1;
    for (const SynthPhoneme& ph : out.phonemes)
      if (ph.word == static_cast<int>(i)) last_end = std::max(last_end, ph.end);
    if (last_end >= out.words[i].start) out.words[i].end = std::min(out.words[i].end, last_end);
  }
  // Marks: the start of the token they precede (espeak's event when it gave one and there is no token).
  for (const auto& [name, token] : piece.marks) {
    SynthMark m{name, total, false};
    for (const auto& [index, t] : mark_events)
      if (index < collect.mark_names.size() && collect.mark_names[index] == name) m.from_event = true, m.time = t;
    if (token < out.words.size()) m.time = out.words[token].start;
    else if (!m.from_event) m.time = total;
    out.marks.push_back(std::move(m));
  }
  return out;
}

}  // namespace dubravka::realizer::speech
