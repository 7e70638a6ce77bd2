#pragma once
// Lip sync on the character: the speech player's mouth (viseme weights and jaw opening at time t) as a
// channel source for the motion engine's face layer, so poses carry the visemes of what is being said.
#include "dubravka/realizer/motion/face.hpp"
#include "dubravka/realizer/speech/speech_engine.hpp"

namespace dubravka::realizer::speech {

// How far the jaw (AU26) opens on the loudest speech; the visemes already shape the lips, so the jaw only
// adds the loudness-driven opening on top.
inline constexpr float kJawFromLoudness = 0.5f;

// The player must outlive the returned source.
motion::ChannelSource mouth_channels(const SpeechPlayer& player);

}  // namespace dubravka::realizer::speech
