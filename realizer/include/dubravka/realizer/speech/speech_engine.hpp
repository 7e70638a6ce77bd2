#pragma once
// Speech in the realizer: the SpeechTiming providers the planner asks for word times, and the
// SpeechPlayer that speaks when a speech behaviour starts (TTS or a recording), keeps the audio
// (WAV timeline, PortAudio, output.audio.block on the bus) and answers the motion side's question
// "what is the mouth doing at time t" (viseme channel weights and jaw opening).
//
// Timing modes:
//   exact               synthesize first (espeak-ng events), plan with the real word starts
//   predicted           the word-timing network only: plan at once, no TTS needed in advance
//   predicted+corrected plan from the network; when the speech starts and the TTS gives its events,
//                       Realizer::retime_speech() moves every sync point not yet reported
//   estimated           the realizer core's syllable estimate (no speech module involved)
#include <algorithm>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "dubravka/core/bus.hpp"
#include "dubravka/realizer/realizer.hpp"
#include "dubravka/realizer/speech/audio.hpp"
#include "dubravka/realizer/speech/echo_feed.hpp"
#include "dubravka/realizer/speech/lipsync.hpp"
#include "dubravka/realizer/speech/recorded.hpp"
#include "dubravka/realizer/speech/tts.hpp"
#include "dubravka/realizer/speech/word_timing.hpp"
#include "dubravka/realizer/speech_timing.hpp"

namespace dubravka::realizer::speech {

enum class TimingMode { Estimated, Exact, Predicted, PredictedCorrected };
std::optional<TimingMode> parse_timing_mode(std::string_view text);  // "exact", "predicted", "predicted+corrected", "estimated"
std::string_view timing_mode_name(TimingMode mode);

// Syntheses and recordings by text (and voice), shared by the timing providers and the player so a
// speech is synthesized once. Thread-safe; keeps the most recent `capacity` entries.
class SpeechCache {
 public:
  explicit SpeechCache(std::size_t capacity = 64) : capacity_(capacity) {}
  std::shared_ptr<const Synthesis> synthesis(const std::vector<std::string>& words, const Voice& voice);
  std::shared_ptr<const RecordedSpeech> recording(const std::string& file, const std::vector<std::string>& words);

 private:
  std::size_t capacity_;
  std::mutex mutex_;
  std::deque<std::pair<std::string, std::shared_ptr<const Synthesis>>> syntheses_;
  std::deque<std::pair<std::string, std::shared_ptr<const RecordedSpeech>>> recordings_;
};

// Times of a recording: its alignment (or the <sync time> marks, which the planner prefers).
SpeechTimes recorded_times(const RecordedSpeech& r);
SpeechTimes synthesis_times(const Synthesis& s);

class ExactSpeechTiming final : public SpeechTiming {
 public:
  ExactSpeechTiming(Voice voice, std::shared_ptr<SpeechCache> cache) : voice_(std::move(voice)), cache_(std::move(cache)) {}
  SpeechTimes time(const std::vector<std::string>& words, const std::string& audio_file) const override;

 private:
  Voice voice_;
  std::shared_ptr<SpeechCache> cache_;
};

class PredictedSpeechTiming final : public SpeechTiming {
 public:
  // `model` may be null (no weights): then the realizer core's syllable estimate is used.
  PredictedSpeechTiming(Voice voice, std::shared_ptr<const DurationModel> model, std::shared_ptr<SpeechCache> cache)
      : voice_(std::move(voice)), model_(std::move(model)), cache_(std::move(cache)) {}
  SpeechTimes time(const std::vector<std::string>& words, const std::string& audio_file) const override;

 private:
  Voice voice_;
  std::shared_ptr<const DurationModel> model_;
  std::shared_ptr<SpeechCache> cache_;
  EstimatedSpeechTiming fallback_;
};

// Our network for a voice from assets/timing (null, with `warning`, when there are no weights).
std::shared_ptr<const TimingNetwork> load_timing_network(const std::string& voice, std::string* warning = nullptr);

// The timing provider for a mode (Estimated: the core's EstimatedSpeechTiming).
std::unique_ptr<SpeechTiming> make_speech_timing(TimingMode mode, const Voice& voice, std::shared_ptr<SpeechCache> cache,
                                                 std::vector<std::string>* warnings = nullptr);

// One utterance as it is spoken.
struct SpokenSpeech {
  std::string block, behaviour;
  double start = 0;                           // realizer global seconds
  std::shared_ptr<const Synthesis> synthesis; // TTS (null for a recording)
  std::shared_ptr<const RecordedSpeech> recording;
  LipSync lips;
  SpeechTimes times;                          // the real word starts
  double duration() const { return lips.duration(); }
  // Its block ended before the speech did (replaced, interrupted, stopped): heard until then only.
  std::optional<double> cut;                  // realizer global seconds
  // What is heard of it, in order: the speech's own seconds [from, to) played from global time `at`.
  // One piece, unless its block was paused (a visitor's barge-in): each resume starts a piece from the
  // sample where the pause stopped it. Set by the player (empty: the whole line from `start`).
  struct Piece {
    double at = 0, from = 0, to = 0;
    double end() const { return at + (to - from); }
  };
  std::vector<Piece> pieces;
  std::optional<double> paused;               // while its block is paused: since when (global seconds)
  double heard() const;                       // seconds of it heard (so far, while paused)
  double end() const;                         // global time of its last sample heard
  // The speech's own time heard at global time t; nullopt before, after, or in a pause.
  std::optional<double> speech_time(double t) const;
  const std::vector<std::int16_t>& samples() const;
  int sample_rate() const;
};

class SpeechPlayer {
 public:
  struct Options {
    Voice voice;
    TimingMode mode = TimingMode::Exact;
    bool keep_timeline = false;  // mix every utterance into one buffer on the realizer's time base (for WAV output)
    // Utterances kept for mouth() and spoken(): the most recent ones (and any still being heard). A
    // kiosk speaks for months; each kept line holds its lip sync and its audio.
    std::size_t keep_spoken = 16;
    // Warnings kept for warnings(): the most recent ones (a missing recording warns at every line).
    std::size_t keep_warnings = 64;
    double echo_ahead = 0.25;  // s of her voice sent to the echo reference before they play (EchoFeed)
  };
  // Watches `realizer` for speech starts. `cache` should be the one the realizer's timing provider uses.
  // A speech whose synthesis fails is not played: the realizer reports it (warningFeedback of type
  // SPEECH_FAILED) and the block runs on silently. A speech whose block is paused (blockPaused: a
  // high-priority block, or Realizer::pause) falls silent then in every output (the timeline, the
  // loudspeaker, the mouth) and goes on from the same sample when it resumes. output.audio.block (the
  // recognizer's echo reference, EchoFeed) follows what is heard: sent in pieces as it plays, nothing
  // of a pause or after a cut, the rest after a resume.
  SpeechPlayer(Realizer& realizer, Options options, std::shared_ptr<SpeechCache> cache);
  ~SpeechPlayer();
  SpeechPlayer(const SpeechPlayer&) = delete;
  SpeechPlayer& operator=(const SpeechPlayer&) = delete;

  void set_output(AudioOutput* output) { output_ = output; }  // live playback (may be null)
  // Fault injection (operations tests, drills): the synthesis of these utterances (1 = the first TTS
  // speech started) is stopped by its audio consumer at the first audio, as a dying sound path would.
  void fail_utterances(std::vector<int> numbers) { fail_utterances_ = std::move(numbers); }
  void attach(Bus& bus, Clock& clock);                         // publishes output.audio.block
  // Sends the echo reference due by now (EchoFeed::send): call it as time passes (the kiosk's tick),
  // with no lock held that a bus handler takes.
  void send_echo() { echo_.send(); }

  // For the motion side: the mouth at realizer global time t (silence when nobody speaks).
  MouthFrame mouth(double global_time) const;
  std::vector<SpokenSpeech> spoken() const;  // the kept utterances, oldest first (Options::keep_spoken)
  std::size_t spoken_count() const;          // every utterance spoken so far, kept or not
  // The kept warnings, oldest first, after a line counting the older ones no longer kept (if any).
  std::vector<std::string> warnings() const;
  // The timeline buffer (keep_timeline), from global time 0.
  AudioBuffer timeline() const;

 private:
  void on_feedback(const Feedback& f);
  void start_speech(const std::string& block, const std::string& behaviour, double global);
  void cut_speech(const std::string& block, double global);  // its block ended at `global`
  void pause_speech(const std::string& block, double global);
  void resume_speech(const std::string& block, double global);
  // Adds (sign 1) or takes back (-1) the piece's samples from the speech's second `from` on (mutex_ held).
  void mix(const SpokenSpeech& s, const SpokenSpeech::Piece& piece, double from, int sign);
  void keep_warnings(const std::vector<std::string>& warnings);  // mutex_ held
  Realizer& realizer_;
  Options options_;
  std::shared_ptr<SpeechCache> cache_;
  int observer_ = -1;
  AudioOutput* output_ = nullptr;
  Bus* bus_ = nullptr;
  Clock* clock_ = nullptr;
  mutable std::mutex mutex_;
  std::deque<SpokenSpeech> spoken_;
  std::size_t spoken_dropped_ = 0;
  std::deque<std::string> warnings_;
  std::size_t warnings_dropped_ = 0;
  AudioBuffer timeline_;
  int tts_utterances_ = 0;
  std::vector<int> fail_utterances_;
  EchoFeed echo_;
};

}  // namespace dubravka::realizer::speech
