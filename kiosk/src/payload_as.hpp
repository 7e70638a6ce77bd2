#pragma once
// A message's payload as T: the typed value when it was published in this process, else decoded from
// its JSON (a message read back from an event log without a registry entry for it).
#include <optional>

#include "dubravka/core/message.hpp"

namespace dubravka::kiosk {

template <class T>
std::optional<T> payload_as(const Message& m) {
  if (m.type != T::kType) return std::nullopt;
  if (const T* typed = m.get<T>()) return *typed;
  try {
    return m.payload_json().get<T>();
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

}  // namespace dubravka::kiosk
