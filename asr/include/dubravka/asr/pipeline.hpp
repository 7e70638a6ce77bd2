#pragma once
// The speech recognizer on the bus.
//
// In:  input.audio.block (each microphone; its user area comes with the block), output.audio.block
//      (what the agent plays: self-voice suppression), dialogue.grammar (what to listen for from the
//      next utterance on), input.source.status (a microphone that fails ends its utterance there).
// Out: input.speech.activity (speech start and end per channel), input.speech.recognized (text,
//      words with times, speaker area), input.speech.unrecognized, input.speech.collision.
//
// Audio is analysed as it arrives, on the publisher's thread (inline subscriptions: cheap, nothing is
// lost and nothing waits in a queue; Endpointer); each finished utterance goes to its channel's
// decoder thread (one pocketsphinx decoder per channel, so both channels decode at once) and is
// decoded whole against the grammar in force when it ended.
#include <memory>
#include <string>
#include <vector>

#include "dubravka/asr/endpointer.hpp"
#include "dubravka/asr/recognizer.hpp"
#include "dubravka/core/bus.hpp"
#include "dubravka/core/clock.hpp"

namespace dubravka::asr {

struct AsrOptions {
  EndpointerOptions endpoint;
  RecognizerOptions recognizer;
  std::string source = "asr";        // messages are published as from this source
  bool decode_collisions = false;    // also decode utterances that collided (normally only reported)
  // Decode on the thread that delivers the audio, at the endpoint, instead of on a worker per channel:
  // a replay then gets each result at the same session time on every run.
  bool decode_inline = false;
  // Workers start decoding during the end silence (EndpointerOptions::speculate_after, = tail) and
  // publish that result at the endpoint when the speaker said no more; same result, sooner.
  bool decode_ahead = true;
};

struct AsrStats {
  int utterances = 0, recognized = 0, unrecognized = 0, collisions = 0, grammar_errors = 0;
  int grammars_taken = 0;            // grammars handed to the recognizers (a worker's: as soon as they come)
  int decoded_ahead = 0;             // results decoded during the end silence (a worker's, see speculate_after)
  int decoded_ahead_wasted = 0;      // such decodes not used: the speaker went on or the grammar changed
  double audio_seconds = 0;          // decoded
  double cpu_seconds = 0;            // spent decoding
  std::vector<double> latencies;     // s from the endpoint decision to the published result (wall)
};

class AsrPipeline {
 public:
  // Subscribes at once; decoders are loaded when their channel first delivers audio.
  AsrPipeline(Bus& bus, Clock& clock, AsrOptions options = {});
  ~AsrPipeline();
  AsrPipeline(const AsrPipeline&) = delete;
  AsrPipeline& operator=(const AsrPipeline&) = delete;

  // As a dialogue.grammar message would; throws InputError for a bad grammar (the old one stays).
  void set_grammar(const RecognitionGrammar& grammar);
  // Known microphones and their areas up front (otherwise learned from the audio blocks).
  void add_microphone(const std::string& microphone, const std::string& area);
  // End of input: ends open utterances, waits until everything is decoded and published.
  void finish();
  AsrStats stats() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace dubravka::asr
