#include "dubravka/realizer/speech/speech_engine.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "dubravka/core/message.hpp"
#include "dubravka/core/speech_messages.hpp"

namespace dubravka::realizer::speech {

std::optional<TimingMode> parse_timing_mode(std::string_view t) {
  if (t == "exact") return TimingMode::Exact;
  if (t == "predicted") return TimingMode::Predicted;
  if (t == "predicted+corrected") return TimingMode::PredictedCorrected;
  if (t == "estimated") return TimingMode::Estimated;
  return std::nullopt;
}

std::string_view timing_mode_name(TimingMode m) {
  switch (m) {
    case TimingMode::Exact: return "exact";
    case TimingMode::Predicted: return "predicted";
    case TimingMode::PredictedCorrected: return "predicted+corrected";
    case TimingMode::Estimated: return "estimated";
  }
  return "estimated";
}

namespace {
std::string key_of(const std::vector<std::string>& words, const std::string& extra) {
  std::string k = extra + "\x1f";
  for (const std::string& w : words) k += w + "\x1e";
  return k;
}
std::string voice_key(const Voice& v) {
  return v.name + "/" + std::to_string(v.rate) + "/" + std::to_string(v.pitch) + "/" + std::to_string(v.volume) + "/" + std::to_string(v.range);
}
}  // namespace

std::shared_ptr<const Synthesis> SpeechCache::synthesis(const std::vector<std::string>& words, const Voice& voice) {
  std::string key = key_of(words, voice_key(voice));
  {
    std::lock_guard lock(mutex_);
    for (auto& [k, s] : syntheses_)
      if (k == key) return s;
  }
  auto s = std::make_shared<const Synthesis>(Tts::instance().say_words(words, {}, voice));
  for (const std::string& w : s->warnings) spdlog::warn("speech: {}", w);
  if (!s->error.empty()) return s;  // not kept: the next time tries again
  std::lock_guard lock(mutex_);
  syntheses_.emplace_back(key, s);
  while (syntheses_.size() > capacity_) syntheses_.pop_front();
  return s;
}

std::shared_ptr<const RecordedSpeech> SpeechCache::recording(const std::string& file, const std::vector<std::string>& words) {
  std::string key = key_of(words, file);
  {
    std::lock_guard lock(mutex_);
    for (auto& [k, r] : recordings_)
      if (k == key) return r;
  }
  auto r = std::make_shared<const RecordedSpeech>(load_recorded_speech(file, words));
  for (const std::string& w : r->warnings) spdlog::warn("speech {}: {}", file, w);
  std::lock_guard lock(mutex_);
  recordings_.emplace_back(key, r);
  while (recordings_.size() > capacity_) recordings_.pop_front();
  return r;
}

SpeechTimes synthesis_times(const Synthesis& s) {
  SpeechTimes t;
  t.word_starts = s.word_starts();
  t.duration = s.duration();
  for (std::size_t i = 1; i < t.word_starts.size(); ++i) t.word_starts[i] = std::max(t.word_starts[i], t.word_starts[i - 1]);
  if (!t.word_starts.empty()) t.duration = std::max(t.duration, t.word_starts.back());
  return t;
}

SpeechTimes recorded_times(const RecordedSpeech& r) {
  SpeechTimes t;
  for (const AlignedWord& w : r.alignment.words) t.word_starts.push_back(t.word_starts.empty() ? w.start : std::max(w.start, t.word_starts.back()));
  t.duration = r.audio.duration();
  if (!t.word_starts.empty()) t.duration = std::max(t.duration, t.word_starts.back());
  return t;
}

SpeechTimes ExactSpeechTiming::time(const std::vector<std::string>& words, const std::string& audio_file) const {
  if (!audio_file.empty()) {
    auto r = cache_->recording(audio_file, words);
    if (r->ok) return recorded_times(*r);
    return EstimatedSpeechTiming().time(words, {});
  }
  return synthesis_times(*cache_->synthesis(words, voice_));
}

SpeechTimes PredictedSpeechTiming::time(const std::vector<std::string>& words, const std::string& audio_file) const {
  if (!audio_file.empty()) {
    auto r = cache_->recording(audio_file, words);
    if (r->ok) return recorded_times(*r);
  }
  if (!model_) return fallback_.time(words, audio_file);
  SpeechTimes t;
  t.word_starts = model_->starts(words, voice_.rate, &t.duration);
  return t;
}

std::shared_ptr<const TimingNetwork> load_timing_network(const std::string& voice, std::string* warning) {
  auto net = std::make_shared<TimingNetwork>();
  std::string error;
  std::string base = voice.substr(0, voice.find('+'));
  // The voice's own weights, else those of its language (variants only change pitch and formants).
  for (const std::string& name : {voice, base + "+f3", base}) {
    if (net->load(timing_weights_path(name), &error)) return net;
  }
  if (warning) *warning = "no word-timing weights for voice '" + voice + "' (" + error + "): using the syllable estimate";
  return nullptr;
}

std::unique_ptr<SpeechTiming> make_speech_timing(TimingMode mode, const Voice& voice, std::shared_ptr<SpeechCache> cache,
                                                 std::vector<std::string>* warnings) {
  switch (mode) {
    case TimingMode::Exact: return std::make_unique<ExactSpeechTiming>(voice, std::move(cache));
    case TimingMode::Predicted:
    case TimingMode::PredictedCorrected: {
      std::string warning;
      auto net = load_timing_network(voice.name, &warning);
      if (!net && warnings) warnings->push_back(warning);
      return std::make_unique<PredictedSpeechTiming>(voice, std::move(net), std::move(cache));
    }
    case TimingMode::Estimated: break;
  }
  return std::make_unique<EstimatedSpeechTiming>();
}

const std::vector<std::int16_t>& SpokenSpeech::samples() const {
  static const std::vector<std::int16_t> none;
  if (synthesis) return synthesis->samples;
  if (recording) return recording->audio.samples;
  return none;
}

int SpokenSpeech::sample_rate() const {
  if (synthesis) return synthesis->sample_rate;
  if (recording) return recording->audio.sample_rate;
  return 22050;
}

SpeechPlayer::SpeechPlayer(Realizer& realizer, Options options, std::shared_ptr<SpeechCache> cache)
    : realizer_(realizer),
      options_(std::move(options)),
      cache_(cache ? std::move(cache) : std::make_shared<SpeechCache>()),
      echo_(options_.echo_ahead) {
  timeline_.sample_rate = Tts::instance().available() ? Tts::instance().sample_rate() : 22050;
  observer_ = realizer_.add_observer([this](const Feedback& f) { on_feedback(f); }, true);
}

SpeechPlayer::~SpeechPlayer() { realizer_.remove_observer(observer_); }

void SpeechPlayer::attach(Bus& bus, Clock& clock) {
  bus_ = &bus;
  clock_ = &clock;
  echo_.attach(bus, clock);
}

void SpeechPlayer::on_feedback(const Feedback& f) {
  if (f.kind == "blockProgress" && f.id == f.block + ":end") return cut_speech(f.block, f.global_time);
  if (f.kind == "blockPaused") return pause_speech(f.block, f.global_time);
  if (f.kind == "blockResumed") return resume_speech(f.block, f.global_time);
  if (f.kind != "syncPointProgress") return;
  const std::string suffix = ":start";
  if (f.id.size() <= f.block.size() + 1 + suffix.size() || f.id.compare(f.id.size() - suffix.size(), suffix.size(), suffix) != 0) return;
  std::string behaviour = f.id.substr(f.block.size() + 1, f.id.size() - f.block.size() - 1 - suffix.size());
  start_speech(f.block, behaviour, f.global_time);
}

void SpeechPlayer::start_speech(const std::string& block, const std::string& behaviour, double global) {
  std::optional<BehaviourSpec> spec = realizer_.behaviour_spec(block, behaviour);
  if (!spec || spec->type != BehaviourType::Speech) return;
  SpokenSpeech s;
  s.block = block;
  s.behaviour = behaviour;
  s.start = global;
  std::vector<std::string> warnings;
  if (!spec->audio_file.empty()) {
    s.recording = cache_->recording(spec->audio_file, spec->words);
    for (const std::string& w : s.recording->warnings) warnings.push_back(block + ":" + behaviour + ": " + w);
    if (!s.recording->ok) {
      std::lock_guard lock(mutex_);
      keep_warnings(warnings);
      return;
    }
    s.lips = s.recording->lips;
    s.times = recorded_times(*s.recording);
  } else {
    Voice voice = options_.voice;
    if (auto v = spec->attributes.find("voice"); v != spec->attributes.end() && !v->second.empty()) voice.name = v->second;
    const int n = ++tts_utterances_;
    const auto& fail = fail_utterances_;
    if (std::find(fail.begin(), fail.end(), n) != fail.end())
      s.synthesis = std::make_shared<const Synthesis>(
          Tts::instance().say_words(spec->words, {}, voice, [](const std::int16_t*, std::size_t) { return false; }));
    else
      s.synthesis = cache_->synthesis(spec->words, voice);
    for (const std::string& w : s.synthesis->warnings) warnings.push_back(block + ":" + behaviour + ": " + w);
    if (!s.synthesis->error.empty()) {
      {
        std::lock_guard lock(mutex_);
        keep_warnings(warnings);
      }
      realizer_.report_failure(block, behaviour, warning::kSpeechFailed, "speech synthesis failed: " + s.synthesis->error);
      return;
    }
    s.lips = LipSync::from_synthesis(*s.synthesis);
    s.times = synthesis_times(*s.synthesis);
  }
  if (options_.mode == TimingMode::PredictedCorrected) realizer_.retime_speech(block, behaviour, s.times);
  const std::vector<std::int16_t>& samples = s.samples();
  if (output_) output_->play(samples.data(), samples.size());
  if (clock_ && !samples.empty()) {
    echo_.play(block, std::make_shared<const std::vector<std::int16_t>>(samples), s.sample_rate(), 0, clock_->now(), global);
    echo_.send();  // its first piece now (never inside the recognizer's handler: a start comes from update())
  }
  std::lock_guard lock(mutex_);
  keep_warnings(warnings);
  s.pieces = {{global, 0.0, s.duration()}};
  mix(s, s.pieces.front(), 0.0, 1);
  spoken_.push_back(std::move(s));
  // The oldest lines go once there are more than keep_spoken, unless still heard at the newest's start.
  const double newest = spoken_.back().start;
  while (spoken_.size() > std::max<std::size_t>(1, options_.keep_spoken) && !spoken_.front().paused &&
         spoken_.front().end() + LipSync::kBlend < newest) {
    spoken_.pop_front();
    ++spoken_dropped_;
  }
}

// A block that ends before its speech does (REPLACE, an interrupt, stop) silences it then: the rest
// leaves the timeline and the loudspeaker, and the mouth closes. A paused speech is silent already.
void SpeechPlayer::cut_speech(const std::string& block, double global) {
  std::lock_guard lock(mutex_);
  for (SpokenSpeech& s : spoken_) {
    if (s.block != block || s.cut || s.pieces.empty()) continue;
    if (s.paused) {
      s.cut = global;
      continue;
    }
    SpokenSpeech::Piece& last = s.pieces.back();
    // Only an early end: with predicted timing alone the plan's end may fall a little before the audio's.
    const double slack = options_.mode == TimingMode::Predicted ? 0.5 : 1e-3;
    if (global >= last.end() - slack) continue;
    s.cut = global;
    echo_.stop(block, global);
    if (output_ && &s == &spoken_.back()) output_->stop();
    const double from = std::clamp(last.from + (global - last.at), last.from, last.to);
    mix(s, last, from, -1);
    last.to = from;
  }
}

// Her block is paused (a visitor cuts in): the rest of the line leaves every output until it resumes.
void SpeechPlayer::pause_speech(const std::string& block, double global) {
  std::lock_guard lock(mutex_);
  for (SpokenSpeech& s : spoken_) {
    if (s.block != block || s.cut || s.paused || s.pieces.empty()) continue;
    SpokenSpeech::Piece& last = s.pieces.back();
    if (global >= last.end()) continue;  // heard to its end already
    const double from = std::clamp(last.from + (global - last.at), last.from, last.to);
    if (output_ && &s == &spoken_.back()) output_->stop();
    mix(s, last, from, -1);
    last.to = from;
    s.paused = global;
    echo_.stop(block, global);
  }
}

// ... and goes on from the sample where it stopped, now. The echo reference's rest is only noted here
// and sent at the next tick: this runs inside the recognizer's own result handler (his result -> the
// dialogue's bmla:interrupt -> here), which takes the reference under the lock it holds (a deadlock).
void SpeechPlayer::resume_speech(const std::string& block, double global) {
  std::lock_guard lock(mutex_);
  for (SpokenSpeech& s : spoken_) {
    if (s.block != block || s.cut || !s.paused || s.pieces.empty()) continue;
    s.paused.reset();
    const double from = s.pieces.back().to;
    s.pieces.push_back({std::max(global, s.pieces.back().end()), from, s.duration()});
    mix(s, s.pieces.back(), from, 1);
    const std::vector<std::int16_t>& samples = s.samples();
    const auto first = std::min(samples.size(), static_cast<std::size_t>(from * s.sample_rate() + 0.5));
    if (output_ && first < samples.size()) output_->play(samples.data() + first, samples.size() - first);
    if (clock_ && first < samples.size())
      echo_.play(block, std::make_shared<const std::vector<std::int16_t>>(samples), s.sample_rate(), first,
                 clock_->now() + from_seconds(s.pieces.back().at - global), s.pieces.back().at);
  }
}

void SpeechPlayer::mix(const SpokenSpeech& s, const SpokenSpeech::Piece& piece, double from, int sign) {
  const std::vector<std::int16_t>& samples = s.samples();
  if (!options_.keep_timeline || samples.empty()) return;
  AudioBuffer audio{s.sample_rate(), samples};
  if (audio.sample_rate != timeline_.sample_rate) audio = resample(audio, timeline_.sample_rate);
  const double rate = timeline_.sample_rate;
  // Sample i of the speech is heard at timeline sample at + i - first: the same rounding every time,
  // so what a pause or a cut takes back is exactly what was added.
  const auto at = static_cast<std::size_t>(std::max(0.0, piece.at) * rate + 0.5);
  const auto first = static_cast<std::size_t>(std::max(0.0, piece.from) * rate + 0.5);
  const auto begin = std::max(first, static_cast<std::size_t>(std::max(0.0, from) * rate + 0.5));
  const std::size_t end = audio.samples.size();
  if (begin >= end) return;
  if (sign > 0 && timeline_.samples.size() < at + end - first) timeline_.samples.resize(at + end - first, 0);
  for (std::size_t i = begin; i < end && at + i - first < timeline_.samples.size(); ++i) {
    std::int16_t& out = timeline_.samples[at + i - first];
    out = static_cast<std::int16_t>(std::clamp(out + sign * audio.samples[i], -32768, 32767));
  }
}

MouthFrame SpeechPlayer::mouth(double t) const {
  std::lock_guard lock(mutex_);
  for (auto it = spoken_.rbegin(); it != spoken_.rend(); ++it) {
    if (std::optional<double> at = it->speech_time(t)) return it->lips.at(*at);
  }
  MouthFrame silent;
  silent.visemes[kSil] = 1;
  return silent;
}

double SpokenSpeech::heard() const {
  if (pieces.empty()) return cut ? std::clamp(*cut - start, 0.0, duration()) : duration();
  double sum = 0;
  for (const Piece& p : pieces) sum += p.to - p.from;
  return sum;
}

double SpokenSpeech::end() const { return pieces.empty() ? start + heard() : pieces.back().end(); }

// The mouth blends out over LipSync::kBlend after the last sample, but closes at once in a pause.
std::optional<double> SpokenSpeech::speech_time(double t) const {
  if (pieces.empty()) {
    if (t >= start && t <= start + heard() + LipSync::kBlend) return t - start;
    return std::nullopt;
  }
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const Piece& p = pieces[i];
    const bool last = i + 1 == pieces.size();
    if (t >= p.at && t <= p.end() + (last && !paused ? LipSync::kBlend : 0.0)) return p.from + (t - p.at);
  }
  return std::nullopt;
}

std::vector<SpokenSpeech> SpeechPlayer::spoken() const {
  std::lock_guard lock(mutex_);
  return {spoken_.begin(), spoken_.end()};
}

std::size_t SpeechPlayer::spoken_count() const {
  std::lock_guard lock(mutex_);
  return spoken_dropped_ + spoken_.size();
}

void SpeechPlayer::keep_warnings(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) {
    warnings_.push_back(w);
    if (warnings_.size() > std::max<std::size_t>(1, options_.keep_warnings)) {
      warnings_.pop_front();
      ++warnings_dropped_;
    }
  }
}

std::vector<std::string> SpeechPlayer::warnings() const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> out;
  if (warnings_dropped_ > 0) out.push_back(std::to_string(warnings_dropped_) + " earlier warnings not kept");
  out.insert(out.end(), warnings_.begin(), warnings_.end());
  return out;
}

AudioBuffer SpeechPlayer::timeline() const {
  std::lock_guard lock(mutex_);
  return timeline_;
}

}  // namespace dubravka::realizer::speech
