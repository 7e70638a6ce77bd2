#include "speech_corpus.hpp"

#include "dubravka/asr/capture.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>

#include <unistd.h>

#include "dubravka/asr/audio.hpp"
#include "dubravka/core/paths.hpp"

namespace dubravka::asr::testing {

std::vector<Voice> tour_voices() {
  return {{"en-us", 150, 50}, {"en-us+f3", 170, 60}, {"en-gb", 140, 45}, {"en-gb-x-rp+m3", 175, 40},
          {"en-us+f2", 140, 70}, {"en-gb-scotland", 160, 50}};
}

std::string describe(const Voice& v) { return v.name + "@" + std::to_string(v.rate) + "wpm/p" + std::to_string(v.pitch); }

Samples speak(const std::string& text, const Voice& voice) {
  const auto dir = std::filesystem::temp_directory_path() / "dubravka_asr_speech";
  std::filesystem::create_directories(dir);
  const std::string key = voice.name + "_" + std::to_string(voice.rate) + "_" + std::to_string(voice.pitch) + "_" + text;
  const auto file = dir / (std::to_string(std::hash<std::string>{}(key)) + ".wav");
  if (!std::filesystem::exists(file)) {
    const auto tmp = dir / (file.stem().string() + "." + std::to_string(::getpid()) + ".tmp.wav");
    std::string quoted;
    for (char c : text)
      if (std::isalnum(static_cast<unsigned char>(c)) || c == ' ' || c == '\'' || c == ',' || c == '.' || c == '?') quoted += c;
    const std::string cmd = "espeak-ng -v '" + voice.name + "' -s " + std::to_string(voice.rate) + " -p " + std::to_string(voice.pitch) +
                            " -w '" + tmp.string() + "' \"" + quoted + "\" >/dev/null 2>&1";
    if (std::system(cmd.c_str()) != 0) return {};
    std::filesystem::rename(tmp, file);
  }
  try {
    return load_wav(file).samples;
  } catch (...) {
    return {};
  }
}

double speech_level_db(const Samples& s) {
  std::vector<double> levels;
  for (std::size_t i = 0; i + 160 <= s.size(); i += 160) levels.push_back(level_db(std::span<const std::int16_t>(s.data() + i, 160)));
  if (levels.empty()) return -120;
  std::sort(levels.rbegin(), levels.rend());
  const std::size_t n = std::max<std::size_t>(1, levels.size() / 3);  // the loudest third
  double sum = 0;
  for (std::size_t i = 0; i < n; ++i) sum += std::pow(10.0, levels[i] / 10);
  return 10 * std::log10(sum / n);
}

static std::int16_t clip(double v) { return static_cast<std::int16_t>(std::clamp(std::lround(v), -32768L, 32767L)); }

static Samples add_noise_at(const Samples& samples, double speech, double snr_db, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, 1);
  const double noise_rms = 32768.0 * std::pow(10.0, (speech - snr_db) / 20.0);
  Samples out(samples.size());
  double rumble = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    rumble = 0.995 * rumble + 0.1 * n(rng);
    const double hum = std::sin(2 * M_PI * 100.0 * static_cast<double>(i) / 16000.0);
    const double v = 0.8 * n(rng) + 0.4 * rumble + 0.35 * hum;
    out[i] = clip(samples[i] + noise_rms * v);
  }
  return out;
}

Samples add_noise(const Samples& samples, double snr_db, unsigned seed) {
  return add_noise_at(samples, speech_level_db(samples), snr_db, seed);
}

Samples pad_in_noise(const Samples& clip, double before_s, double after_s, double snr_db, unsigned seed) {
  return add_noise_at(pad(clip, before_s, after_s), speech_level_db(clip), snr_db, seed);
}

Samples pad(const Samples& samples, double before_s, double after_s) {
  Samples out(static_cast<std::size_t>(before_s * 16000), 0);
  out.insert(out.end(), samples.begin(), samples.end());
  out.resize(out.size() + static_cast<std::size_t>(after_s * 16000), 0);
  return out;
}

Samples trim(const Samples& samples) {
  std::size_t first = samples.size(), last = 0;
  for (std::size_t i = 0; i + 160 <= samples.size(); i += 160)
    if (level_db(std::span<const std::int16_t>(samples.data() + i, 160)) > -50) {
      first = std::min(first, i);
      last = i + 160;
    }
  if (first >= last) return {};
  return Samples(samples.begin() + static_cast<std::ptrdiff_t>(first), samples.begin() + static_cast<std::ptrdiff_t>(last));
}

Samples scale(const Samples& samples, double gain_db) {
  const double g = std::pow(10.0, gain_db / 20.0);
  Samples out(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) out[i] = clip(samples[i] * g);
  return out;
}

Samples mix(const Samples& a, const Samples& b, double gain_db, double delay_s) {
  const double g = std::pow(10.0, gain_db / 20.0);
  const std::size_t d = static_cast<std::size_t>(std::max(0.0, delay_s) * 16000);
  Samples out(std::max(a.size(), b.size() + d), 0);
  for (std::size_t i = 0; i < out.size(); ++i) {
    double v = i < a.size() ? a[i] : 0;
    if (i >= d && i - d < b.size()) v += g * b[i - d];
    out[i] = clip(v);
  }
  return out;
}

Samples speed(const Samples& s, double factor) {
  // Resample to 16000/factor Hz, then treat as 16 kHz.
  return resample(s, 16000, static_cast<int>(std::lround(16000 / factor)));
}

std::string read_text(const std::filesystem::path& file) {
  const auto p = file.is_absolute() ? file : std::filesystem::path(DUBRAVKA_TEST_DATA) / file;
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string tour_grammar() { return read_text("data/tour_waiting.jsgf"); }
std::string firsttime_grammar() { return read_text("data/tour_firsttime.jsgf"); }

std::vector<std::string> closed_sentences(const std::string& jsgf) {
  auto g = parse_jsgf(jsgf);
  std::vector<std::string> out;
  for (auto& r : g.rules) {
    if (!r.is_public) continue;
    const auto& body = r.body;
    auto flat = [](const JsgfExpansion& e) -> std::optional<std::string> {
      if (e.kind == JsgfExpansion::Kind::Token) return e.text;
      if (e.kind != JsgfExpansion::Kind::Sequence) return std::nullopt;
      std::string s;
      for (auto& c : e.children) {
        if (c.kind != JsgfExpansion::Kind::Token) return std::nullopt;
        s += (s.empty() ? "" : " ") + c.text;
      }
      return s;
    };
    if (body.kind == JsgfExpansion::Kind::Alternatives) {
      for (auto& c : body.children)
        if (auto s = flat(c)) out.push_back(*s);
    } else if (auto s = flat(body)) {
      out.push_back(*s);
    }
  }
  return out;
}

std::vector<std::string> out_of_grammar_sentences() {
  return {"i would like a pizza with mushrooms",
          "what is the weather like tomorrow",
          "my brother plays the guitar very badly",
          "please turn off the television",
          "the quick brown fox jumps over the lazy dog",
          "do you sell postcards and stamps",
          "we are looking for a good restaurant",
          "is there a bus to the airport",
          "my phone battery is almost empty",
          "football is more fun than tennis",
          "could you call a taxi for us",
          "this ice cream tastes wonderful",
          "our hotel room has a beautiful view",
          "i forgot my umbrella on the train",
          "where can we rent bicycles",
          "let us take a photograph together",
          "my children are hungry and tired",
          "do you speak german or french",
          "the museum closes at six o'clock",
          "how much does a coffee cost here"};
}

std::filesystem::path shared_speech_dir() { return shared_assets_dir() / "speech"; }
std::filesystem::path pocketsphinx_testdata_dir() { return "/usr/share/pocketsphinx/test/data"; }

static Samples load(const std::filesystem::path& p) {
  try {
    return load_wav(p).samples;
  } catch (...) {
    return {};
  }
}

static Samples slice(const Samples& s, double from, double to) {
  const std::size_t a = std::min(s.size(), static_cast<std::size_t>(from * 16000));
  const std::size_t b = std::min(s.size(), static_cast<std::size_t>(to * 16000));
  return Samples(s.begin() + static_cast<std::ptrdiff_t>(a), s.begin() + static_cast<std::ptrdiff_t>(b));
}

std::vector<Recording> speech_command_words() {
  const auto dir = shared_speech_dir() / "speech_commands";
  std::vector<Recording> out;
  auto add_split = [&](const std::string& file, std::vector<std::string> words) {
    Samples s = load(dir / file);
    if (s.empty()) return;
    for (std::size_t i = 0; i < words.size(); ++i) out.push_back({file + "#" + std::to_string(i), words[i], slice(s, i * 1.0, (i + 1) * 1.0)});
  };
  add_split("yes.wav", {"yes"});
  add_split("yes_no_go_stop.wav", {"yes", "no", "go", "stop"});
  add_split("right_left_up.wav", {"right", "left", "up"});
  add_split("down.wav", {"down"});
  return out;
}

std::vector<Recording> librispeech_clips() {
  const auto dir = shared_speech_dir() / "librispeech";
  std::vector<Recording> out;
  for (auto [f, t] : std::vector<std::pair<std::string, std::string>>{
           {"testing_routine.wav", "this isn't part of your testing routine is it"},
           {"another_engineer.wav", "another engineer rushed toward the door to see what was happening outside"},
           {"another_door.wav", "and he walked immediately out of the apartment by another door"},
           {"i_tell_you.wav", "i tell you it is not poison she cried"}}) {
    Samples s = load(dir / f);
    if (!s.empty()) out.push_back({"librispeech/" + f, t, std::move(s)});
  }
  return out;
}

std::vector<Recording> rhasspy_clips() {
  const auto dir = shared_speech_dir() / "rhasspy";
  std::vector<Recording> out;
  for (auto [f, t] : std::vector<std::pair<std::string, std::string>>{{"what_time_is_it.wav", "what time is it"},
                                                                      {"whats_the_date_today.wav", "what's the date today"},
                                                                      {"play_the_beatles.wav", "play the beatles"},
                                                                      {"set_timer.wav", "set a timer"},
                                                                      {"this_is_a_test.wav", "this is a test"},
                                                                      {"turn_on_the_lamp.wav", "turn on the lamp"}}) {
    Samples s = load(dir / f);
    if (!s.empty()) out.push_back({"rhasspy/" + f, t, std::move(s)});
  }
  return out;
}

std::vector<Recording> pocketsphinx_librivox_clips() {
  const auto dir = pocketsphinx_testdata_dir() / "librivox";
  std::vector<Recording> out;
  std::ifstream in(dir / "transcription");
  std::string line;
  while (std::getline(in, line)) {
    const auto open = line.rfind('('), close = line.rfind(')');
    if (open == std::string::npos || close == std::string::npos) continue;
    const std::string id = line.substr(open + 1, close - open - 1);
    std::string text = line.substr(0, open);
    for (const char* tag : {"<s>", "</s>"})
      if (auto p = text.find(tag); p != std::string::npos) text.erase(p, std::string(tag).size());
    std::istringstream ws(text);
    std::string w, clean;
    while (ws >> w) clean += (clean.empty() ? "" : " ") + w;
    Samples s = load(dir / (id + ".wav"));
    if (!s.empty()) out.push_back({"librivox/" + id, clean, std::move(s)});
  }
  return out;
}

std::vector<Recording> pocketsphinx_cards_clips() {
  const auto dir = pocketsphinx_testdata_dir() / "cards";
  std::vector<Recording> out;
  std::ifstream in(dir / "cards.transcription");
  std::string line;
  while (std::getline(in, line)) {
    const auto open = line.rfind('('), close = line.rfind(')');
    if (open == std::string::npos || close == std::string::npos) continue;
    const std::string id = line.substr(open + 1, close - open - 1);
    std::string text = line.substr(0, open);
    for (const char* tag : {"<s>", "</s>"})
      if (auto p = text.find(tag); p != std::string::npos) text.erase(p, std::string(tag).size());
    std::istringstream ws(text);
    std::string w, clean;
    while (ws >> w) clean += (clean.empty() ? "" : " ") + w;
    Samples s = load(dir / (id + ".wav"));
    if (!s.empty()) out.push_back({"cards/" + id, clean, std::move(s)});
  }
  return out;
}

std::string sentence_grammar(const std::vector<std::string>& sentences, const std::string& name) {
  std::string g = "#JSGF V1.0;\ngrammar " + name + ";\npublic <s> = ";
  for (std::size_t i = 0; i < sentences.size(); ++i) g += (i ? " | " : "") + sentences[i];
  return g + ";\n";
}

Samples questions_in_a_row(const std::vector<std::string>& texts) {
  Samples audio(8000, 0);
  for (auto& s : texts) {
    Samples q = pad(trim(speak(s, {"en-us", 150, 50})), 0, 1.2);
    audio.insert(audio.end(), q.begin(), q.end());
  }
  return add_noise(audio, 35, 3);
}

void speak_into_microphone(Bus& bus, Clock& clock, const Samples& audio, const std::string& name) {
  CaptureOptions options;
  options.realtime = true;
  Capture capture(bus, clock, options);
  capture.add(std::make_unique<MemorySource>(audio, SourceSpec{name, name}, clock.now()));
  capture.start();
  capture.wait_files();
}

}  // namespace dubravka::asr::testing
