#include "dubravka/asr/session_source.hpp"

#include <stdexcept>

#include "dubravka/core/session_reader.hpp"

namespace dubravka::asr {

struct SessionMicSource::State {
  VirtualClock clock;
  std::unique_ptr<SessionReader> reader;
  std::int64_t next_sample = 0;
};

SessionMicSource::SessionMicSource(const Session& session, const std::string& microphone_id, Duration block)
    : AudioSource({}, false), session_(session), block_(block) {
  session_.cameras.clear();
  session_.microphones.clear();
  for (auto& m : session.microphones)
    if (m.id == microphone_id) session_.microphones.push_back(m);
  if (session_.microphones.empty()) throw std::invalid_argument("session " + session.name + " has no microphone '" + microphone_id + "'");
  spec_.microphone = microphone_id;
  spec_.area = session_.microphones.front().area;
}

SessionMicSource::~SessionMicSource() = default;

void SessionMicSource::open() {
  state_ = std::make_unique<State>();
  state_->clock.set(session_.start);
  SessionReaderOptions o;
  o.audio_block = block_;
  state_->reader = std::make_unique<SessionReader>(session_, state_->clock, o);
}

std::optional<AudioChunk> SessionMicSource::read() {
  if (!state_) throw SourceError("session microphone " + spec_.microphone + ": not open");
  auto ev = state_->reader->next();
  if (!ev) {
    for (auto& s : state_->reader->take_status_changes())
      if (s.state == SourceStatus::State::Failed) throw SourceError(s.detail.empty() ? "recording failed" : s.detail);
    if (!state_->reader->problems().empty()) throw SourceError(state_->reader->problems().back().to_string());
    return std::nullopt;
  }
  auto* block = std::get_if<AudioBlock>(&ev->data);
  if (!block) return read();
  AudioChunk c;
  c.time = ev->time;
  c.first_sample = block->first_sample;
  c.samples = std::move(block->samples);
  return c;
}

void SessionMicSource::close() { state_.reset(); }

}  // namespace dubravka::asr
