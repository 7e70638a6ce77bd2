#pragma once
// One microphone of a recorded session (the recording reader), as an AudioSource.
#include <memory>

#include "dubravka/asr/audio_source.hpp"
#include "dubravka/core/session.hpp"

namespace dubravka::asr {

class SessionMicSource final : public AudioSource {
 public:
  // Throws std::invalid_argument when the session has no microphone `microphone_id`.
  SessionMicSource(const Session& session, const std::string& microphone_id, Duration block = std::chrono::milliseconds(20));
  ~SessionMicSource() override;
  void open() override;
  std::optional<AudioChunk> read() override;
  void close() override;

  struct State;

 private:
  Session session_;  // a copy holding this microphone only
  Duration block_;
  std::unique_ptr<State> state_;
};

}  // namespace dubravka::asr
