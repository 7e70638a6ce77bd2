#pragma once
// What crosses the broker: one JSON object per message, the event log's fields plus the sender.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "dubravka/core/message.hpp"
#include "dubravka/core/message_registry.hpp"

namespace dubravka::mqtt {

// sender: the client that sent it (its own messages come back from the broker and are skipped);
// seq: the sender's own count of what it sent at the message type's QoS, so receivers can count what
// the broker lost.
std::string encode_envelope(const Message& m, const std::string& sender, std::uint64_t seq);

struct Envelope {
  Message message;
  std::string sender;
  std::uint64_t seq = 0;
};

// The message on `topic` (which must be prefix + its type), or nullopt with the reason in *error.
std::optional<Envelope> decode_envelope(std::string_view topic, std::string_view prefix, std::string_view data,
                                        const MessageRegistry& registry, std::string* error, bool* foreign);

}  // namespace dubravka::mqtt
