#include "dubravka/core/event_log.hpp"

#include <spdlog/spdlog.h>

#include <cerrno>
#include <cstring>

namespace dubravka {

using nlohmann::json;

std::string encode_event_line(const Message& m) {
  json j = {{"seq", m.sequence},
            {"type", m.type},
            {"source", m.source},
            {"origin_ns", to_ns(m.origin)},
            {"created_ns", to_ns(m.created)},
            {"payload", m.payload_json()}};
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

// Writer.

EventLogWriter::EventLogWriter(const std::filesystem::path& path) : path_(path) {
  out_.open(path, std::ios::out | std::ios::trunc);
  if (!out_) throw InputError(Diagnostic{path, 0, 0, "cannot create event log"});
  out_ << json{{"dubravka_event_log", kEventLogVersion}}.dump() << '\n';
}

EventLogWriter::~EventLogWriter() {
  try {
    close();
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
  }
}

void EventLogWriter::write(const Message& message) {
  const std::string line = encode_event_line(message);
  std::lock_guard lock(mutex_);
  if (status_.failing && !reopen(message.created)) {
    ++status_.lost;
    return;
  }
  if (!out_.is_open()) return;
  out_ << line << '\n';
  if (keep_going_) out_.flush();  // a kiosk's log: a refused write is seen, and counted, at its own message
  if (!out_) {
    const std::string reason = std::string("write failed (") + std::strerror(errno) + ") after " + std::to_string(written_) + " messages";
    if (!keep_going_) throw InputError(Diagnostic{path_, 0, 0, reason});
    status_.failing = true;
    status_.reason = reason;
    ++status_.lost;
    last_try_ = message.created;
    return;
  }
  ++written_;
}

void EventLogWriter::keep_going(Duration retry) {
  std::lock_guard lock(mutex_);
  keep_going_ = true;
  retry_ = retry;
}

EventLogWriter::Status EventLogWriter::status() const {
  std::lock_guard lock(mutex_);
  return status_;
}

// Called with the mutex held. What the failed stream buffered is gone; what reached the file stays, and a
// line cut in the middle is skipped by the reader as a bad line.
bool EventLogWriter::reopen(TimePoint now) {
  if (now - last_try_ < retry_) return false;
  last_try_ = now;
  out_.close();
  out_.clear();
  out_.open(path_, std::ios::out | std::ios::app);
  if (out_) out_ << '\n' << std::flush;  // ends a line cut by the failure, so the next one is whole
  if (!out_) {
    status_.reason = std::string("cannot reopen (") + std::strerror(errno) + ")";
    return false;
  }
  status_.failing = false;
  return true;
}

void EventLogWriter::attach(Bus& bus, const std::string& pattern) {
  SubscribeOptions options;
  options.name = "event log " + path_.filename().string();
  options.overflow = Overflow::Block;
  subscriptions_.push_back(bus.subscribe(pattern, [this](const Message& m) { write(m); }, options));
}

void EventLogWriter::close() {
  for (auto& s : subscriptions_) s.unsubscribe();
  subscriptions_.clear();
  std::lock_guard lock(mutex_);
  if (!out_.is_open()) return;
  out_.flush();
  const bool ok = static_cast<bool>(out_) || keep_going_;  // a tolerant log's losses are in status()
  out_.close();
  if (!ok) throw InputError(Diagnostic{path_, 0, 0, "could not flush the event log"});
}

std::uint64_t EventLogWriter::written() const {
  std::lock_guard lock(mutex_);
  return written_;
}

// Reader.

EventLogReader::EventLogReader(const std::filesystem::path& path, const MessageRegistry& registry,
                               EventLogReadOptions options)
    : file_(std::make_unique<std::ifstream>(path)), in_(file_.get()), name_(path.string()), registry_(registry),
      options_(options) {
  if (!*file_) throw InputError(Diagnostic{path, 0, 0, "cannot open event log (missing or unreadable)"});
  read_header();
}

EventLogReader::EventLogReader(std::istream& in, std::string name, const MessageRegistry& registry,
                               EventLogReadOptions options)
    : in_(&in), name_(std::move(name)), registry_(registry), options_(options) {
  read_header();
}

void EventLogReader::read_header() {
  std::string text;
  if (!std::getline(*in_, text)) throw InputError(Diagnostic{name_, 1, 0, "empty file: not a Dubravka event log"});
  line_ = 1;
  json header;
  try {
    header = json::parse(text, nullptr, false);
  } catch (const json::exception&) {
    header = json::value_t::discarded;
  }
  if (header.is_discarded() || !header.is_object() || !header.contains("dubravka_event_log"))
    throw InputError(Diagnostic{name_, 1, 1, "not a Dubravka event log (the first line must be {\"dubravka_event_log\":1})"});
  const auto& version = header["dubravka_event_log"];
  if (!version.is_number_integer() || version.get<int>() != kEventLogVersion)
    throw InputError(Diagnostic{name_, 1, 1, "event log version " + version.dump() + " is not supported (this build reads " +
                                                 std::to_string(kEventLogVersion) + ")"});
}

void EventLogReader::problem(std::string reason, int column) {
  Diagnostic d{name_, line_, column, std::move(reason)};
  if (options_.strict) throw InputError(d);
  problems_.push_back(std::move(d));
}

namespace {

// Returns an error text, or empty when the field is present with the wanted kind.
template <class Check>
std::string require(const json& j, const char* key, Check is_kind, const char* kind) {
  auto it = j.find(key);
  if (it == j.end()) return std::string("missing \"") + key + "\"";
  if (!is_kind(*it)) return std::string("\"") + key + "\" must be " + kind;
  return {};
}

}  // namespace

std::optional<Message> EventLogReader::next() {
  std::string text;
  while (std::getline(*in_, text)) {
    ++line_;
    const bool complete = !in_->eof();  // getline stopped at a newline, not at the end of the data
    if (text.empty()) continue;
    json j;
    try {
      j = json::parse(text);
    } catch (const json::parse_error& e) {
      auto [l, c] = line_column_at(text, e.byte > 0 ? e.byte - 1 : 0);
      (void)l;
      problem(complete ? std::string("malformed JSON: ") + e.what() : "truncated last line (the log was cut off)", c);
      continue;
    } catch (const json::exception& e) {  // e.g. a number too large for any type
      problem(std::string("unreadable JSON: ") + e.what());
      continue;
    }
    if (!j.is_object()) {
      problem("a line must hold one JSON object");
      continue;
    }
    auto is_string = [](const json& v) { return v.is_string(); };
    auto is_int = [](const json& v) { return v.is_number_integer(); };
    auto is_uint = [](const json& v) { return v.is_number_unsigned(); };
    std::string error;
    for (auto check : {require(j, "type", is_string, "a string"), require(j, "seq", is_uint, "a whole number >= 0"),
                       require(j, "origin_ns", is_int, "an integer"), require(j, "created_ns", is_int, "an integer")}) {
      if (error.empty()) error = check;
    }
    if (error.empty() && j.contains("source") && !j["source"].is_string()) error = "\"source\" must be a string";
    if (!error.empty()) {
      problem(error);
      continue;
    }
    Message m;
    m.type = j["type"].get<std::string>();
    m.source = j.value("source", "");
    m.sequence = j["seq"].get<std::uint64_t>();
    m.origin = from_ns(j["origin_ns"].get<std::int64_t>());
    m.created = from_ns(j["created_ns"].get<std::int64_t>());
    json payload = j.contains("payload") ? j["payload"] : json::object();
    try {
      m.payload = registry_.decode(m.type, payload);
    } catch (const std::exception& e) {
      m.payload = std::make_shared<JsonPayload>(payload);
      problem("payload does not fit " + m.type + " (kept as JSON): " + e.what());
    }
    return m;
  }
  return std::nullopt;
}

std::vector<Message> read_event_log(const std::filesystem::path& path, const MessageRegistry& registry,
                                    std::vector<Diagnostic>* problems) {
  EventLogReader reader(path, registry);
  std::vector<Message> out;
  while (auto m = reader.next()) out.push_back(std::move(*m));
  if (problems) *problems = reader.problems();
  return out;
}

}  // namespace dubravka
