#include "envelope.hpp"

#include <nlohmann/json.hpp>

#include "dubravka/core/time.hpp"

namespace dubravka::mqtt {

using nlohmann::json;

std::string encode_envelope(const Message& m, const std::string& sender, std::uint64_t seq) {
  json j = {{"type", m.type},
            {"source", m.source},
            {"sender", sender},
            {"seq", seq},
            {"origin_ns", to_ns(m.origin)},
            {"created_ns", to_ns(m.created)},
            {"payload", m.payload_json()}};
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::optional<Envelope> decode_envelope(std::string_view topic, std::string_view prefix, std::string_view data,
                                        const MessageRegistry& registry, std::string* error, bool* foreign) {
  *foreign = false;
  if (topic.substr(0, prefix.size()) != prefix || topic.size() == prefix.size()) {
    *foreign = true;
    *error = "topic outside " + std::string(prefix);
    return std::nullopt;
  }
  const std::string_view type = topic.substr(prefix.size());
  json j = json::parse(data.begin(), data.end(), nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    *error = "not a JSON object";
    return std::nullopt;
  }
  try {
    Envelope e;
    e.message.type = j.at("type").get<std::string>();
    if (e.message.type != type) {
      *foreign = true;
      *error = "type " + e.message.type + " sent on the topic of " + std::string(type);
      return std::nullopt;
    }
    e.message.source = j.at("source").get<std::string>();
    e.sender = j.at("sender").get<std::string>();
    e.seq = j.at("seq").get<std::uint64_t>();
    e.message.origin = from_ns(j.at("origin_ns").get<std::int64_t>());
    e.message.created = from_ns(j.at("created_ns").get<std::int64_t>());
    e.message.payload = registry.decode(e.message.type, j.at("payload"));
    return e;
  } catch (const json::exception& ex) {
    *error = ex.what();
    return std::nullopt;
  }
}

}  // namespace dubravka::mqtt
