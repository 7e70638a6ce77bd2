#pragma once
// One microphone's recording through the kiosk's recognition, on the caller's thread: endpointed as
// the pipeline does (Endpointer) and every utterance decoded whole (Recognizer). For evaluations and
// tools that need the kiosk's result for a WAV without a bus.
#include <cstdint>
#include <span>
#include <vector>

#include "dubravka/asr/endpointer.hpp"
#include "dubravka/asr/recognizer.hpp"

namespace dubravka::asr {

class Listener {
 public:
  explicit Listener(EndpointerOptions endpoint = {}, RecognizerOptions recognizer = {});  // throws ModelError
  void set_grammar(const RecognitionGrammar& grammar);  // throws InputError

  // 16 kHz mono; one result per utterance the endpointer found, in order.
  std::vector<Decoded> listen(std::span<const std::int16_t> samples);

 private:
  EndpointerOptions endpoint_;
  Recognizer recognizer_;
};

}  // namespace dubravka::asr
