#pragma once
// What the synthesis wrapper's two files share (tts.cpp: the engine and voices; tts_run.cpp: synthesis
// with its events).
#include <espeak-ng/speak_lib.h>

#include <mutex>

namespace dubravka::realizer::speech::tts_detail {

// The recognizer's pronunciation guesser uses the same engine (core/espeak_engine.hpp).
std::mutex& engine_mutex();

// espeak-ng's synthesis callback: the samples and events of the call in progress (tts_run.cpp).
int synth_callback(short* wav, int count, espeak_EVENT* events);

}  // namespace dubravka::realizer::speech::tts_detail
