#pragma once
// The bus across processes and machines: an MQTT bridge (libmosquitto, threaded loop).
//
// Local subscribers get every message at once, as on the LocalBus; what is published here is also sent
// to the broker on `dubravka/<kiosk>/<message.type>`, and what other clients of the same kiosk send
// arrives here, decoded by the MessageRegistry, as if it had been published locally. Components do not
// know which bus they are on.
#include <chrono>
#include <cstdint>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>

#include "dubravka/core/bus.hpp"
#include "dubravka/core/message_registry.hpp"

namespace dubravka::mqtt {

// The broker refused the client, could not be reached, or the bus address is malformed.
class MqttError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct MqttBusOptions {
  std::string host = "127.0.0.1";  // loopback by default: a kiosk's broker is not on the network unless asked
  int port = 1883;
  std::string kiosk;               // topic prefix dubravka/<kiosk>/; letters, digits, '-', '_' only
  std::string username;            // empty: anonymous
  std::string password;
  std::string ca_file;             // non-empty: TLS, the broker's certificate checked against this CA
  std::string client_id;           // empty: made from the kiosk name and the process id
  int keepalive_s = 10;
  std::chrono::milliseconds connect_timeout{5000};
  unsigned reconnect_min_s = 1;    // backoff between reconnection attempts doubles up to the max
  unsigned reconnect_max_s = 16;
  std::size_t queue_capacity = 8192;  // outgoing messages waiting for the network; the oldest are dropped
  std::size_t max_in_flight = 1024;   // handed to libmosquitto and not yet written (QoS 0) or acknowledged
  // Never sent: raw media, whose JSON carries metadata only (the pixels and samples stay beside their
  // device; perception and ASR run there and publish what they found).
  std::set<std::string, std::less<>> local_only = {"input.camera.frame", "input.audio.block", "output.audio.block"};
  // Sent retained, so that a component started later (or restarted) resumes from the last one.
  std::set<std::string, std::less<>> retained = {"input.users", "dialogue.grammar", "kiosk.health"};
  // Take the broker's retained messages when connecting. A replay turns this off: it is decided by
  // its recording alone, not by what an earlier run left on the broker.
  bool resume_retained = true;
  // Taken even with resume_retained off: a component's own saved state (the dialogue's), which it
  // checks itself against the run it joins.
  std::set<std::string, std::less<>> resume_always;
};

// Parses mqtt://[user[:password]@]host[:port]/kiosk-name (mqtts:// for TLS; then the CA file comes from
// DUBRAVKA_MQTT_CA). A password not in the address is taken from DUBRAVKA_MQTT_PASSWORD.
MqttBusOptions parse_bus_url(const std::string& url);

// QoS of a message type: 0 for streams (frames, audio, motion, faces, poses, voice activity), 1 else.
int qos_for(std::string_view type);

struct MqttStats {
  std::uint64_t sent = 0;                // handed to the broker
  std::uint64_t queue_dropped = 0;       // lost to a full outgoing queue
  std::uint64_t unconfirmed = 0;         // in flight when the connection was lost (may or may not have arrived)
  std::uint64_t received = 0;            // accepted from other clients of this kiosk
  std::uint64_t lost = 0;                // gaps in other senders' sequence numbers
  std::uint64_t duplicates = 0;          // a sender's sequence number seen again (QoS 1 redelivery)
  std::uint64_t foreign = 0;             // refused: topic outside dubravka/<kiosk>/ or not its type
  std::uint64_t malformed = 0;           // refused: not an envelope, or a payload that does not fit its type
  std::uint64_t retained_skipped = 0;    // retained messages refused (resume_retained off)
  std::uint64_t connects = 0;            // successful connections (the first and every reconnection)
  std::uint64_t disconnects = 0;         // connections lost
  bool connected = false;
};

class MqttBus final : public Bus {
 public:
  // Connects and waits for the broker's answer; throws MqttError with the reason when it refuses or
  // cannot be reached within connect_timeout.
  explicit MqttBus(MqttBusOptions options, MessageRegistry registry = MessageRegistry::with_core_types());
  ~MqttBus() override;
  MqttBus(const MqttBus&) = delete;
  MqttBus& operator=(const MqttBus&) = delete;

  bool publish(Message message) override;
  Subscription subscribe(const std::string& pattern, Handler handler, SubscribeOptions options = {}) override;
  void end_of_stream(const std::string& source) override;
  // The retained messages the broker had at connection (the last users, grammar, health), published
  // here once the components have subscribed; later ones are published as they come. Returns how many.
  std::size_t take_retained();
  // At shutdown, once everything queued has gone, the broker's retained message of `type` is cleared
  // (an empty retained publish): a process that saved its state there and ends cleanly leaves none
  // behind. A process that dies does not get there, so its restart still finds the state.
  void clear_retained_at_shutdown(std::string type);
  // Delivers what is queued locally, sends what waits for the broker (a few seconds at most), disconnects.
  void shutdown() override;
  // The local subscriptions, plus "mqtt out" (dropped: queue drops) and "mqtt in" (dropped: gaps).
  BusStats stats() const override;

  MqttStats mqtt_stats() const;
  const std::string& prefix() const;      // "dubravka/<kiosk>/"
  const std::string& client_id() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace dubravka::mqtt
