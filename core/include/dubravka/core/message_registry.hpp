#pragma once
// Turns JSON payloads back into typed ones by message type (event log reader, network transports).
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "dubravka/core/message.hpp"

namespace dubravka {

class MessageRegistry {
 public:
  using Decoder = std::function<std::shared_ptr<const Payload>(const nlohmann::json&)>;

  template <class T>
  void add() {
    decoders_[std::string(T::kType)] = [](const nlohmann::json& j) -> std::shared_ptr<const Payload> {
      return std::make_shared<TypedPayload<T>>(j.get<T>());
    };
  }
  bool knows(const std::string& type) const { return decoders_.count(type) != 0; }

  // A typed payload for known types, a JsonPayload for unknown ones. Throws nlohmann::json::exception
  // when a known type's JSON does not fit it.
  std::shared_ptr<const Payload> decode(const std::string& type, const nlohmann::json& payload) const;

  // The registry with every message type core defines.
  static MessageRegistry with_core_types();

 private:
  std::map<std::string, Decoder, std::less<>> decoders_;
};

}  // namespace dubravka
