#pragma once
// Serves a recorded session's frames and audio blocks in time order, moving a virtual clock to each
// one's timestamp, and publishes them on the bus for replay.
#include <memory>
#include <optional>
#include <variant>

#include "dubravka/core/bus.hpp"
#include "dubravka/core/clock.hpp"
#include "dubravka/core/media.hpp"
#include "dubravka/core/session.hpp"

namespace dubravka {

struct SessionEvent {
  TimePoint time;      // when it was captured
  std::string source;  // "camera.<id>" or "mic.<id>"
  std::variant<VideoFrame, AudioBlock> data;
};

struct SessionReaderOptions {
  Duration audio_block = std::chrono::milliseconds(20);
};

class SessionReader {
 public:
  SessionReader(const Session& session, VirtualClock& clock, SessionReaderOptions options = {});
  ~SessionReader();
  SessionReader(const SessionReader&) = delete;
  SessionReader& operator=(const SessionReader&) = delete;

  // The earliest item not yet served (cameras before microphones at equal times), after setting the
  // clock to its time; nullopt when every stream has ended. A stream that fails mid-way ends there,
  // with a problem recorded and a SourceStatus in failed_sources().
  std::optional<SessionEvent> next();
  // When the item next() would serve was captured (the clock is not moved); nullopt at the end.
  std::optional<TimePoint> next_time() const;
  const std::vector<Diagnostic>& problems() const { return problems_; }
  // Streams that failed since the last call (for the replay to announce).
  std::vector<SourceStatus> take_status_changes();

  struct Stream;

 private:
  Stream* earliest() const;

  const Session& session_;
  VirtualClock& clock_;
  std::vector<std::unique_ptr<Stream>> streams_;
  std::vector<Diagnostic> problems_;
  std::vector<SourceStatus> status_changes_;
};

struct ReplayOptions {
  SessionReaderOptions reader;
  // 0 plays as fast as possible; 1 in real time (paced by `wall`), 2 twice as fast, ...
  double speed = 0;
  Clock* wall = nullptr;
};

struct ReplayStats {
  std::int64_t frames = 0;
  std::int64_t audio_blocks = 0;
  std::int64_t audio_samples = 0;
  Duration played{};  // from the session start to the last item
  std::vector<Diagnostic> problems;
};

// Publishes every item as input.camera.frame / input.audio.block (origin = capture time) and
// input.source.status when streams start, end or fail; ends each source's stream on the bus.
ReplayStats replay_session(const Session& session, Bus& bus, VirtualClock& clock, const ReplayOptions& options = {});

}  // namespace dubravka
