#pragma once
// Bus traffic as JSON lines: a header line, then one message per line:
//   {"dubravka_event_log":1}
//   {"seq":7,"type":"input.motion.area","source":"motion","origin_ns":...,"created_ns":...,"payload":{...}}
// Used by tests (expected traffic) and by replay (what a run did).
#include <filesystem>
#include <fstream>
#include <istream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dubravka/core/bus.hpp"
#include "dubravka/core/diagnostic.hpp"
#include "dubravka/core/message_registry.hpp"

namespace dubravka {

inline constexpr int kEventLogVersion = 1;

std::string encode_event_line(const Message& message);

class EventLogWriter {
 public:
  // Throws InputError when the file cannot be created.
  explicit EventLogWriter(const std::filesystem::path& path);
  ~EventLogWriter();
  EventLogWriter(const EventLogWriter&) = delete;
  EventLogWriter& operator=(const EventLogWriter&) = delete;

  // Thread-safe. Throws InputError when the disk refuses the write, unless keep_going() was called (then
  // every line is flushed as it is written, so a refused write is counted at the message it loses).
  void write(const Message& message);
  // A kiosk must not stop because its log folder filled up or became read-only: from now on a refused
  // write counts the message as lost instead of throwing, and the file is reopened (appending) at most
  // once per `retry` of message time until writing works again. status() tells the owner what to report.
  void keep_going(Duration retry = std::chrono::seconds(1));
  struct Status {
    bool failing = false;
    std::uint64_t lost = 0;   // messages not written since the log was opened
    std::string reason;       // of the latest failure
  };
  Status status() const;
  // Logs every message matching `pattern` from now on; nothing is dropped (the bus waits instead).
  void attach(Bus& bus, const std::string& pattern = "*");
  void close();
  std::uint64_t written() const;

 private:
  std::filesystem::path path_;
  mutable std::mutex mutex_;
  std::ofstream out_;
  std::uint64_t written_ = 0;
  std::vector<Subscription> subscriptions_;
  bool keep_going_ = false;
  Duration retry_{};
  TimePoint last_try_{};
  Status status_;
  bool reopen(TimePoint now);
};

struct EventLogReadOptions {
  bool strict = false;  // stop at the first bad line (throw InputError) instead of skipping it
};

class EventLogReader {
 public:
  // Reads from a file; throws InputError when it cannot be opened or has no valid header.
  EventLogReader(const std::filesystem::path& path, const MessageRegistry& registry, EventLogReadOptions options = {});
  // Reads from a stream; `name` is used in diagnostics.
  EventLogReader(std::istream& in, std::string name, const MessageRegistry& registry, EventLogReadOptions options = {});

  // The next well-formed message, or nullopt at the end. A bad line is recorded in problems() and
  // skipped (or thrown in strict mode). A payload that does not fit its type is kept as JSON and
  // also recorded, so nothing is lost.
  std::optional<Message> next();
  const std::vector<Diagnostic>& problems() const { return problems_; }
  int line() const { return line_; }

 private:
  void read_header();
  void problem(std::string reason, int column = 0);

  std::unique_ptr<std::ifstream> file_;
  std::istream* in_;
  std::string name_;
  const MessageRegistry& registry_;
  EventLogReadOptions options_;
  std::vector<Diagnostic> problems_;
  int line_ = 0;
};

// Reads a whole log (non-strict); problems go to `problems` when given.
std::vector<Message> read_event_log(const std::filesystem::path& path, const MessageRegistry& registry,
                                    std::vector<Diagnostic>* problems = nullptr);

}  // namespace dubravka
