#pragma once
// Voice activity, endpointing and speaker attribution for the localized microphones.
//
// Audio is cut into 10 ms frames per channel and the channels are analysed together, frame by frame:
//  - a frame is speech on a channel when its level stands out of that channel's noise floor (tracked
//    continuously; start and hold thresholds give hysteresis) and out of the agent's own voice as the
//    microphone hears it: the loudspeaker signal (output.audio.block) is followed, its coupling into
//    each microphone is learned while nobody speaks, and speech must rise above that echo estimate;
//  - it is the channel's *own* speech (its user spoke) only when the channel is not much quieter than
//    the other one: each voice reaches both microphones, but louder in its own (crosstalk rejection);
//  - a run of own speech starts an utterance; a configurable stretch of silence ends it; the audio is
//    kept (with some lead-in) and handed on whole, to be decoded;
//  - when an utterance ends and the other channel carried its own speech at the same time for long
//    enough, both visitors spoke at once: a collision.
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "dubravka/core/time.hpp"

namespace dubravka::asr {

struct EndpointerOptions {
  double end_silence = 0.5;        // s of silence that ends an utterance (<= 0.5 by default)
  double start_speech = 0.08;      // s of own speech that starts one
  double pre_roll = 0.25;          // s of audio kept before the start (the decoder needs a lead-in)
  double tail = 0.15;              // s kept after the last speech frame
  double min_speech = 0.10;        // s: shorter bursts (clicks) are dropped; a "yes" in 10 dB noise has ~0.11 s above the hold threshold
  double max_utterance = 15.0;     // s: longer speech is cut here
  double start_db = 10.0;          // above the noise floor to count as speech
  double hold_db = 6.0;            // above the noise floor to go on counting once speaking
  // Once speaking, a frame this far below the utterance's loudest speech frame is not speech either:
  // a real recording's room tone after the words stands out of the kiosk's quieter floor, yet lies far
  // below the words (0: only the floor counts). Chosen on real_question_tails (kiosk8): vowels and the
  // slow last syllables lie within 25 dB of the peak, the tails' noise frames 30-40 dB below it.
  double end_drop_db = 30.0;
  double min_level_db = -60.0;     // dBFS a speech frame must reach anyway
  double crosstalk_db = 6.0;       // own speech: at most this much quieter than the other channel
  double collision_overlap = 0.2;  // s of simultaneous own speech on both channels for a collision
  double echo_margin_db = 8.0;     // speech must stand this far above the agent's echo
  double echo_window = 0.15;       // s of loudspeaker history the echo estimate looks back on
  double echo_delay = 0.05;        // s: the echo follows her voice by at most this (the coupling is learned on it)
  double double_talk_hold = 0.3;   // s after a frame above the echo during which the echo is not learned
  double max_skew = 0.5;           // s a channel may lag the other before it is taken as silent
  // s of silence after the last speech frame at which a Tentative event hands on the utterance as it
  // would end if nobody spoke again (0: never). At `tail` the samples are already those the final
  // Utterance will carry, so a decoder can start during the rest of the end silence.
  double speculate_after = 0.0;
};

struct Utterance {
  int channel = 0;
  std::string microphone, area;
  TimePoint start, end;            // first and last speech frame (end = the end of the last one)
  double lead_in = 0.0;            // s of audio in `samples` before `start`
  std::vector<std::int16_t> samples;
  double speech_seconds = 0.0;     // frames counted as own speech
  double mean_level_db = 0.0;      // of the speech frames, on this channel
  double level_margin_db = 0.0;    // mean of (this channel - other channel) over the speech frames
  bool collided = false;
};

struct EndpointEvent {
  // Tentative: the utterance so far, while the end silence runs (see speculate_after); an Utterance
  // with the same start and samples follows unless the speaker goes on.
  enum class Kind { SpeechStart, SpeechEnd, Utterance, Collision, Tentative };
  Kind kind = Kind::SpeechStart;
  int channel = 0;
  TimePoint time;                  // start / end of speech; collision: when it was detected
  double overlap = 0.0;            // Collision: s of simultaneous speech
  std::vector<int> channels;       // Collision: who
  std::optional<Utterance> utterance;
};

class Endpointer {
 public:
  explicit Endpointer(EndpointerOptions options = {});

  // A microphone; returns its channel number. Channels can be added at any time.
  int add_channel(const std::string& microphone, const std::string& area);
  int channel_of(const std::string& microphone) const;  // -1 when unknown
  int channels() const { return static_cast<int>(channels_.size()); }

  // Audio of one channel: 16 kHz mono, `time` = when samples[0] was captured.
  std::vector<EndpointEvent> push(int channel, TimePoint time, std::span<const std::int16_t> samples);
  // What the agent plays through the loudspeaker (`time` = when samples[0] leaves it).
  void push_reference(TimePoint time, int sample_rate, std::span<const std::int16_t> samples);
  // The channel's source failed or ended: its current utterance ends now and the others go on alone.
  std::vector<EndpointEvent> close_channel(int channel);
  // End of all input: every open utterance ends.
  std::vector<EndpointEvent> flush();

  const EndpointerOptions& options() const { return options_; }
  double noise_floor_db(int channel) const;
  double echo_coupling_db(int channel) const;
  std::int64_t frames_processed() const { return next_frame_; }

 private:
  struct Frame {
    double level = -120;
    std::vector<std::int16_t> samples;
  };
  struct Channel {
    std::string microphone, area;
    bool closed = false;
    bool closing = false;           // failed or ended: analyse what it sent, expect nothing more
    bool started = false;           // has delivered audio
    TimePoint base;                 // time of the first sample of frame `base_frame`
    std::int64_t base_frame = 0;    // global frame index of the current run's first frame
    std::int64_t run_samples = 0;   // samples received in the current run
    std::vector<std::int16_t> partial;
    std::map<std::int64_t, Frame> frames;   // received, not yet analysed
    std::int64_t latest = -1;       // highest global frame received
    // analysis state
    double noise = -120;
    int noise_frames = 0;
    double coupling = 10.0;         // echo level relative to the loudspeaker signal, dB (from above)
    int double_talk = 0;            // frames left in which the coupling is not learned
    std::deque<std::vector<std::int16_t>> history;  // recent frames (lead-in)
    bool speaking = false;
    int run = 0;                    // consecutive own-speech frames while idle
    std::int64_t start_frame = 0, last_speech = 0;
    int speech_frames = 0;
    double level_sum = 0, margin_sum = 0;
    double peak = -120;             // loudest own speech frame of the utterance
    std::vector<std::int16_t> audio;
    double lead_in = 0;
    bool collided = false;
    std::deque<std::pair<std::int64_t, bool>> own;  // recent own-speech flags
  };

  std::vector<EndpointEvent> process();
  void analyse(std::int64_t g, std::vector<EndpointEvent>& out);
  void end_utterance(int c, std::int64_t end_frame, std::vector<EndpointEvent>& out);
  Utterance utterance_of(const Channel& ch, int c, std::int64_t end_frame, std::vector<std::int16_t> audio) const;
  double overlap_with_others(int c, std::int64_t end_frame, std::vector<int>* who) const;
  void finish_closing(std::int64_t g, std::vector<EndpointEvent>& out);
  TimePoint frame_time(std::int64_t g) const;
  std::int64_t frame_at(TimePoint t) const;
  double reference_level(std::int64_t g, double window) const;

  EndpointerOptions options_;
  std::vector<Channel> channels_;
  bool have_origin_ = false;
  TimePoint origin_;                // time of global frame 0
  std::int64_t next_frame_ = 0;     // next global frame to analyse
  std::map<std::int64_t, double> reference_;  // loudspeaker level per global frame
  std::int64_t last_collision_end_ = -1;
};

}  // namespace dubravka::asr
