#include "dubravka/realizer/speech/tts.hpp"

#include <espeak-ng/speak_lib.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <mutex>

#include <pugixml.hpp>

#include "dubravka/core/espeak_engine.hpp"
#include "utf8.hpp"

namespace dubravka::realizer::speech {
namespace {

// The recognizer's pronunciation guesser uses the same engine (core/espeak_engine.hpp).
std::mutex& engine_mutex() { return core::espeak_engine().mutex; }

// What the synthesis callback fills; only touched under engine_mutex().
struct Collect {
  std::vector<std::int16_t>* samples = nullptr;
  std::vector<espeak_EVENT> events;
  std::vector<std::string> mark_names;  // copies: the event's pointer dies with the call
  const AudioChunk* chunk = nullptr;
  bool stopped = false;
};
Collect* g_collect = nullptr;

int synth_callback(short* wav, int count, espeak_EVENT* events) {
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

std::string xml_escape(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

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

std::vector<double> Synthesis::word_starts() const {
  std::vector<double> out;
  out.reserve(words.size());
  for (const SynthWord& w : words) out.push_back(w.start);
  return out;
}

const SynthMark* Synthesis::mark(const std::string& name) const {
  for (const SynthMark& m : marks)
    if (m.name == name) return &m;
  return nullptr;
}

std::vector<std::string> check_voice(const Voice& v) {
  std::vector<std::string> w;
  if (v.rate < 80 || v.rate > 450) w.push_back("voice rate " + std::to_string(v.rate) + " wpm is outside 80..450: clamped");
  if (v.pitch < 0 || v.pitch > 100) w.push_back("voice pitch " + std::to_string(v.pitch) + " is outside 0..100: clamped");
  if (v.volume < 0 || v.volume > 200) w.push_back("voice volume " + std::to_string(v.volume) + " is outside 0..200: clamped");
  if (v.range < 0 || v.range > 100) w.push_back("voice pitch range " + std::to_string(v.range) + " is outside 0..100: clamped");
  return w;
}

Tts& Tts::instance() {
  static Tts tts;
  return tts;
}

Tts::Tts() {
  std::lock_guard lock(engine_mutex());
  // 20 ms buffers: the first audio is handed out as soon as the first clause is made.
  auto& engine = core::espeak_engine();
  if (engine.sample_rate == 0) {
    const int rate = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, core::kEspeakBufferMs, nullptr,
                                       espeakINITIALIZE_PHONEME_EVENTS | espeakINITIALIZE_DONT_EXIT);
    engine.sample_rate = rate > 0 ? rate : -1;
  }
  const int rate = engine.sample_rate;
  if (rate <= 0) {
    init_error_ = "espeak-ng could not be initialised (is espeak-ng-data installed?)";
    return;
  }
  sample_rate_ = rate;
  espeak_SetSynthCallback(synth_callback);
}

bool Tts::apply_voice(const Voice& wanted, Synthesis& out) {
  Voice v = wanted;
  for (std::string& w : check_voice(v)) out.warnings.push_back(std::move(w));
  v.rate = std::clamp(v.rate, 80, 450);
  v.pitch = std::clamp(v.pitch, 0, 100);
  v.volume = std::clamp(v.volume, 0, 200);
  v.range = std::clamp(v.range, 0, 100);
  auto& engine = core::espeak_engine();
  if (current_ && engine.voice != current_->name) current_.reset();  // someone else set a voice
  if (!current_ || current_->name != v.name) {
    if (v.name.empty() || espeak_SetVoiceByName(v.name.c_str()) != EE_OK) {
      out.warnings.push_back("unknown voice '" + v.name + "': using en+f3");
      v.name = "en+f3";
      if (espeak_SetVoiceByName("en+f3") != EE_OK && espeak_SetVoiceByName("en") != EE_OK) {
        out.warnings.push_back("no English voice in espeak-ng-data: nothing is spoken");
        current_.reset();
        engine.voice.clear();
        return false;
      }
    }
    engine.voice = v.name;
    current_.reset();
  }
  if (!current_ || *current_ != v) {
    espeak_SetParameter(espeakRATE, v.rate, 0);
    espeak_SetParameter(espeakPITCH, v.pitch, 0);
    espeak_SetParameter(espeakVOLUME, v.volume, 0);
    espeak_SetParameter(espeakRANGE, v.range, 0);
    current_ = v;
  }
  out.voice = v;
  return true;
}

bool Tts::has_voice(const std::string& name) {
  if (!available() || name.empty()) return false;
  std::lock_guard lock(engine_mutex());
  bool ok = espeak_SetVoiceByName(name.c_str()) == EE_OK;
  core::espeak_engine().voice = ok ? name : "";
  current_.reset();  // the engine's voice changed: set it again on the next synthesis
  return ok;
}

std::vector<std::string> Tts::phonemes(const std::vector<std::string>& tokens, const std::string& voice) {
  std::vector<std::string> out(tokens.size());
  if (!available()) return out;
  std::lock_guard lock(engine_mutex());
  Synthesis ignored;
  Voice v = current_ ? *current_ : Voice{};
  v.name = voice;
  if (!apply_voice(v, ignored)) return out;
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    const void* text = tokens[i].c_str();
    while (text) {
      const char* p = espeak_TextToPhonemes(&text, espeakCHARS_UTF8, '_' << 8);
      if (!p || !*p) break;
      if (!out[i].empty()) out[i] += ' ';
      out[i] += p;
    }
  }
  return out;
}

std::string Tts::phoneme_stream(const std::vector<std::string>& tokens, const std::string& voice) {
  std::string text, out;
  for (const std::string& t : tokens) text += (text.empty() ? "" : " ") + t;
  if (!available() || text.empty()) return out;
  std::lock_guard lock(engine_mutex());
  Synthesis ignored;
  Voice v = current_ ? *current_ : Voice{};
  v.name = voice;
  if (!apply_voice(v, ignored)) return out;
  const void* p = text.c_str();
  // One call a clause; a clause of no sounds ("--") gives nothing and the next one follows.
  for (std::size_t guard = 0; p && guard <= tokens.size() + 1; ++guard) {
    const char* clause = espeak_TextToPhonemes(&p, espeakCHARS_UTF8, '|' << 8);
    if (!clause) break;
    if (*clause) out += (out.empty() ? "" : " ") + std::string(clause);
  }
  return out;
}

std::vector<std::string> Tts::voices() {
  std::vector<std::string> out;
  if (!available()) return out;
  std::lock_guard lock(engine_mutex());
  for (const espeak_VOICE** v = espeak_ListVoices(nullptr); v && *v; ++v) {
    std::string langs;
    for (const char* p = (*v)->languages; p && *p; p += std::strlen(p) + 1) langs += std::string(langs.empty() ? "" : ",") + (p + 1);
    out.push_back(std::string((*v)->identifier ? (*v)->identifier : "") + " " + langs);
  }
  return out;
}

Synthesis Tts::say(const std::string& text, const Voice& voice, const AudioChunk& chunk) {
  Piece p;
  p.tokens = split_blanks(text);
  std::size_t cp = 0;
  for (std::size_t i = 0; i < p.tokens.size(); ++i) {
    if (i) { p.text += ' '; ++cp; }
    p.token_offsets.push_back(cp);
    p.text += p.tokens[i];
    cp += utf8_length(p.tokens[i]);
  }
  return run(p, voice, chunk);
}

Synthesis Tts::say_words(const std::vector<std::string>& words, const std::vector<SpeechMark>& marks, const Voice& voice,
                         const AudioChunk& chunk) {
  Piece p;
  p.tokens = words;
  p.ssml = !marks.empty();
  std::size_t cp = 0;
  auto add = [&](const std::string& s) {
    p.text += s;
    cp += utf8_length(s);
  };
  if (p.ssml) add("<speak>");
  std::size_t next_mark = 0;
  for (std::size_t i = 0; i <= words.size(); ++i) {
    for (; next_mark < marks.size() && marks[next_mark].word_index <= i; ++next_mark) {
      add("<mark name=\"" + xml_escape(marks[next_mark].id) + "\"/>");
      p.marks.emplace_back(marks[next_mark].id, i);
    }
    if (i == words.size()) break;
    if (i) add(" ");
    p.token_offsets.push_back(cp);
    add(p.ssml ? xml_escape(words[i]) : words[i]);
  }
  if (p.ssml) add("</speak>");
  return run(p, voice, chunk);
}

Synthesis Tts::say_ssml(const std::string& ssml, const Voice& voice, const AudioChunk& chunk) {
  std::string doc = ssml;
  bool has_root = doc.find("<speak") != std::string::npos;
  if (!has_root) doc = "<speak>" + doc + "</speak>";
  pugi::xml_document xml;
  pugi::xml_parse_result parsed = xml.load_buffer(doc.data(), doc.size(), pugi::parse_default, pugi::encoding_utf8);
  std::vector<std::string> pre_warnings;
  Piece p;
  if (!parsed) {
    // Line and column of the error in the text as given.
    std::ptrdiff_t at = parsed.offset - (has_root ? 0 : 7);
    at = std::clamp<std::ptrdiff_t>(at, 0, static_cast<std::ptrdiff_t>(ssml.size()));
    int line = 1, col = 1;
    for (std::ptrdiff_t i = 0; i < at; ++i) {
      if (ssml[static_cast<std::size_t>(i)] == '\n') ++line, col = 1;
      else ++col;
    }
    pre_warnings.push_back("SSML error at line " + std::to_string(line) + ", column " + std::to_string(col) + ": " +
                           parsed.description() + "; speaking the text without its tags");
    std::string plain;
    bool in_tag = false;
    for (char c : ssml) {
      if (c == '<') in_tag = true;
      else if (c == '>' && in_tag) { in_tag = false; plain += ' '; }
      else if (!in_tag) plain += c;
    }
    Synthesis out = say(plain, voice, chunk);
    out.warnings.insert(out.warnings.begin(), pre_warnings.begin(), pre_warnings.end());
    return out;
  }
  // Tokens are the blank-separated runs outside tags; marks come from <mark name>.
  p.ssml = true;
  p.text = doc;
  std::size_t cp = 0;
  bool in_token = false;
  for (std::size_t i = 0; i < doc.size();) {
    if (doc[i] == '<') {
      std::size_t close = doc.find('>', i);
      if (close == std::string::npos) close = doc.size() - 1;
      std::string_view tag(doc.data() + i, close - i + 1);
      if (tag.rfind("<mark", 0) == 0) {
        std::size_t n = tag.find("name=");
        if (n != std::string_view::npos && n + 6 < tag.size()) {
          char q = tag[n + 5];
          std::size_t end = tag.find(q, n + 6);
          if (end != std::string_view::npos) p.marks.emplace_back(std::string(tag.substr(n + 6, end - n - 6)), p.tokens.size());
        }
      }
      cp += utf8_length(tag);
      i = close + 1;
      in_token = false;
      continue;
    }
    unsigned char c = static_cast<unsigned char>(doc[i]);
    std::size_t len = utf8_char_length(c);
    if (std::isspace(c)) {
      in_token = false;
    } else {
      if (!in_token) {
        p.tokens.emplace_back();
        p.token_offsets.push_back(cp);
        in_token = true;
      }
      p.tokens.back().append(doc, i, len);
    }
    ++cp;
    i += len;
  }
  return run(p, voice, chunk);
}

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
