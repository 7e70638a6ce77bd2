#pragma once
// Typed, timestamped messages: the unit of everything that crosses the bus.
//
// A payload is any struct with a `static constexpr std::string_view kType` (a dotted name such as
// "input.motion.area") and nlohmann to_json/from_json functions, so the same message can be written to
// the event log or sent over a network transport.
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "dubravka/core/clock.hpp"

namespace dubravka {

class Payload {
 public:
  virtual ~Payload() = default;
  virtual nlohmann::json to_json() const = 0;
};

template <class T>
class TypedPayload final : public Payload {
 public:
  explicit TypedPayload(T v) : value(std::move(v)) {}
  nlohmann::json to_json() const override { return nlohmann::json(value); }
  T value;
};

// A payload whose C++ type is not known here (read from a log, or from another process).
class JsonPayload final : public Payload {
 public:
  explicit JsonPayload(nlohmann::json v) : value(std::move(v)) {}
  nlohmann::json to_json() const override { return value; }
  nlohmann::json value;
};

struct Message {
  std::string type;         // dotted name, e.g. "input.face.orientation"
  std::string source;       // who published it, e.g. "camera.front" or "motion.left"
  TimePoint origin;         // when it happened in the world (frame or sample time)
  TimePoint created;        // when the message was made
  std::uint64_t sequence = 0;  // assigned by the bus at publish, increasing
  std::shared_ptr<const Payload> payload;

  // The typed payload, or nullptr when the payload is of another type.
  template <class T>
  const T* get() const {
    auto* typed = dynamic_cast<const TypedPayload<T>*>(payload.get());
    return typed ? &typed->value : nullptr;
  }
  nlohmann::json payload_json() const { return payload ? payload->to_json() : nlohmann::json::object(); }
};

template <class T>
Message make_message(T value, std::string source, TimePoint origin, const Clock& clock) {
  Message m;
  m.type = std::string(T::kType);
  m.source = std::move(source);
  m.origin = origin;
  m.created = clock.now();
  m.payload = std::make_shared<TypedPayload<T>>(std::move(value));
  return m;
}

}  // namespace dubravka
