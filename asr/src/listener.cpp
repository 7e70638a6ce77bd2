#include "dubravka/asr/listener.hpp"

#include "dubravka/asr/audio.hpp"

namespace dubravka::asr {

Listener::Listener(EndpointerOptions endpoint, RecognizerOptions recognizer) : endpoint_(endpoint), recognizer_(std::move(recognizer)) {}

void Listener::set_grammar(const RecognitionGrammar& grammar) { recognizer_.set_grammar(grammar); }

std::vector<Decoded> Listener::listen(std::span<const std::int16_t> samples) {
  Endpointer endpointer(endpoint_);  // a fresh noise floor for every recording
  const int channel = endpointer.add_channel("left", "left");
  std::vector<EndpointEvent> events;
  const TimePoint start{};
  // Blocks of 100 ms, as a microphone delivers them.
  constexpr std::size_t kBlock = 1600;
  for (std::size_t i = 0; i < samples.size(); i += kBlock) {
    const auto block = samples.subspan(i, std::min(kBlock, samples.size() - i));
    auto e = endpointer.push(channel, start + from_seconds(static_cast<double>(i) / kSampleRate), block);
    events.insert(events.end(), std::make_move_iterator(e.begin()), std::make_move_iterator(e.end()));
  }
  auto e = endpointer.flush();
  events.insert(events.end(), std::make_move_iterator(e.begin()), std::make_move_iterator(e.end()));
  std::vector<Decoded> out;
  for (auto& ev : events)
    if (ev.kind == EndpointEvent::Kind::Utterance && ev.utterance && !ev.utterance->collided)
      out.push_back(recognizer_.decode(ev.utterance->samples));
  return out;
}

}  // namespace dubravka::asr
