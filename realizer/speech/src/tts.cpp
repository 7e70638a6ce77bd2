// The espeak-ng wrapper: the engine, voices, phoneme queries and the say* forms (synthesis itself: tts_run.cpp).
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

#include "tts_detail.hpp"

namespace dubravka::realizer::speech {

std::mutex& tts_detail::engine_mutex() { return core::espeak_engine().mutex; }

using tts_detail::engine_mutex;

namespace {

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
  espeak_SetSynthCallback(tts_detail::synth_callback);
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

}  // namespace dubravka::realizer::speech
