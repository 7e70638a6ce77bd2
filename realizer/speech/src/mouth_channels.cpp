#include "dubravka/realizer/speech/mouth_channels.hpp"

#include <cstddef>

#include "dubravka/core/face_channels.hpp"

namespace dubravka::realizer::speech {

motion::ChannelSource mouth_channels(const SpeechPlayer& player) {
  return [&player](double t, motion::ChannelSink& sink) {
    const MouthFrame mouth = player.mouth(t);
    for (std::size_t i = 0; i < face::kVisemes.size(); ++i) sink.set(face::kVisemes[i], mouth.visemes[i]);
    sink.set("AU26", mouth.jaw * kJawFromLoudness);
  };
}

}  // namespace dubravka::realizer::speech
