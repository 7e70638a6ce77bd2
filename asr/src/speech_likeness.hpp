#pragma once
// Non-speech rejection before decoding: speech changes its spectral shape all the time (every
// phone has its own), while tones, held musical notes, a buzzing test signal, hum and most machine
// noise keep one shape under a changing loudness; and speech has voiced frames (a pitch of 70-400
// Hz in its vowels), which coughs, claps, door slams and hiss do not.
#include <cstdint>
#include <span>

namespace dubravka::asr {

struct SpeechLikeness {
  double spectral_change_db = 0;  // mean change of the spectral shape between loud frames 20 ms apart
  double formant_change_db = 0;   // the same over six wide bands 50 ms apart (formants, not harmonics)
  double voiced_fraction = 0;     // of the loud frames, those with a pitch of 70-400 Hz
  // Of the frames 15 dB above the background, those whose energy above 3 kHz comes within 6 dB of
  // that below it: fricatives and bursts ("s", "t", "ch"), which a buzz of harmonics never has.
  double hiss_fraction = 0;
  double loud_seconds = 0;        // time within 12 dB of the utterance's peak level
  int loud_frames = 0;
};

// 16 kHz mono; frames of 25 ms every 10 ms.
SpeechLikeness measure_speech_likeness(std::span<const std::int16_t> samples);

}  // namespace dubravka::asr
