#include "dubravka/core/espeak_engine.hpp"

namespace dubravka::core {

EspeakEngine& espeak_engine() {
  static EspeakEngine engine;
  return engine;
}

}  // namespace dubravka::core
