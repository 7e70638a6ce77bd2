#pragma once
// The MQTT bus's state, shared by its public side (mqtt_bus.cpp) and its network side
// (mqtt_network.cpp: libmosquitto's callbacks on its thread, and the sender thread).
#include <mosquitto.h>

#include <atomic>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <vector>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <unordered_set>

#include "dubravka/core/local_bus.hpp"
#include "dubravka/mqtt/mqtt_bus.hpp"
#include "envelope.hpp"

namespace dubravka::mqtt {

inline std::string mosquitto_reason(int rc) {
  if (rc == MOSQ_ERR_ERRNO) return std::strerror(errno);
  return mosquitto_strerror(rc);
}

// Logs the first drop and then every power of two, so a long outage does not flood the log.
inline bool worth_logging(std::uint64_t n) { return (n & (n - 1)) == 0; }

struct MqttBus::Impl {
  MqttBusOptions options;
  MessageRegistry registry;
  std::string prefix;
  std::string client_id;
  std::string broker;  // host:port, for messages
  LocalBus local;
  mosquitto* mosq = nullptr;

  // Connection state and the outgoing queue, guarded by `mutex`.
  mutable std::mutex mutex;
  std::condition_variable changed;
  bool connected = false;
  bool ever_connected = false;
  int refused = 0;         // CONNACK code of a refusal
  int closed_early = 0;    // the first connection closed before CONNACK: libmosquitto's reason
  bool stopping = false;   // shutting down: the sender thread ends once the queue is empty...
  bool abandon = false;    // ...or at once (the broker stayed away)
  std::deque<std::shared_ptr<const Message>> queue;
  std::vector<std::string> clear_at_end;  // retained types cleared at shutdown
  std::size_t high_water = 0;
  std::unordered_set<int> in_flight;  // message ids not yet written (QoS 0) or acknowledged (QoS 1)
  std::unordered_set<int> early;      // ids whose on_publish came before mosquitto_publish returned
  // One count per QoS: the broker keeps each level's order, but a QoS 1 message waiting for its
  // in-flight window is overtaken by QoS 0 ones sent after it.
  std::uint64_t next_seq[2] = {0, 0};
  MqttStats stats;
  std::map<std::string, std::uint64_t> last_seq;  // per sender and QoS ("<sender>/<qos>")
  // Retained messages: held until take_retained(), then delivered at once; each (sender, seq) once.
  int subscribe_mid = -1;
  int marker_mid = -1;
  bool synced = false;  // the broker has sent its retained messages for this connection
  bool taken = false;
  std::map<std::string, Message> held;  // by type
  std::set<std::pair<std::string, std::uint64_t>> retained_seen;
  std::atomic<bool> closed{false};
  std::thread sender;

  explicit Impl(MqttBusOptions o, MessageRegistry r) : options(std::move(o)), registry(std::move(r)) {}

  void on_connect(int rc);
  void on_disconnect(int rc);
  // The broker queues a new subscription's retained messages before anything published after its
  // SUBACK: a marker sent to ourselves then arrives after all of them.
  void on_subscribe(int mid);
  void on_publish(int mid);
  void on_message(const mosquitto_message& msg);
  void on_retained(Envelope e);
  // The sender thread: serializes off the publisher's thread and waits for the broker when it is away.
  void send_loop();
  std::string sync_topic() const;
  static std::string seq_key(const Envelope& e);  // "<sender>/<qos>"
};

}  // namespace dubravka::mqtt
