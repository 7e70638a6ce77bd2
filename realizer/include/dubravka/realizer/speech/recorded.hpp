#pragma once
// Recorded-audio speech (RealActor's <speech><file ref="x.wav"> with <sync time=> marks): the words
// of the text are aligned with the recording by pocketsphinx (a grammar of exactly that word sequence,
// optional silences between words), and phones come from the dictionary pronunciations spread over
// each word's aligned span, for lip sync.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "dubravka/realizer/speech/audio.hpp"
#include "dubravka/realizer/speech/lipsync.hpp"

namespace dubravka::realizer::speech {

struct AlignedWord {
  std::string word;          // the token as given
  double start = 0, end = 0; // seconds from the start of the audio
  bool aligned = false;      // false: not in the dictionary or not found; times interpolated
};

struct Alignment {
  std::vector<AlignedWord> words;
  std::vector<TimedPhone> phones;  // arpabet
  std::vector<std::string> warnings;
  bool ok = false;                 // the recognizer found the word sequence
};

// English acoustic model and dictionary of pocketsphinx-en-us.
struct AlignerModel {
  std::filesystem::path hmm = "/usr/share/pocketsphinx/model/en-us/en-us";
  std::filesystem::path dict = "/usr/share/pocketsphinx/model/en-us/cmudict-en-us.dict";
};

// Thread-safe (one decoder, behind a lock). Audio of any rate (resampled to 16 kHz).
Alignment align_audio(const AudioBuffer& audio, const std::vector<std::string>& words, const AlignerModel& model = {});

// A recording to speak: the audio, its word times (from the alignment) and its lip sync.
struct RecordedSpeech {
  AudioBuffer audio;
  Alignment alignment;
  LipSync lips;
  std::vector<std::string> warnings;
  bool ok = false;  // false: unreadable file (warnings say why); nothing plays
};
RecordedSpeech load_recorded_speech(const std::filesystem::path& file, const std::vector<std::string>& words,
                                    const AlignerModel& model = {});

}  // namespace dubravka::realizer::speech
