#include "dubravka/mqtt/mqtt_bus.hpp"

#include <mosquitto.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <algorithm>
#include <thread>
#include <unordered_set>

#include <spdlog/spdlog.h>

#include "dubravka/core/local_bus.hpp"
#include "envelope.hpp"

namespace dubravka::mqtt {

namespace {

std::once_flag g_lib_init;
std::atomic<int> g_clients{0};  // several buses in one process need distinct client ids

std::string mosquitto_reason(int rc) {
  if (rc == MOSQ_ERR_ERRNO) return std::strerror(errno);
  return mosquitto_strerror(rc);
}

// Logs the first drop and then every power of two, so a long outage does not flood the log.
bool worth_logging(std::uint64_t n) { return (n & (n - 1)) == 0; }

}  // namespace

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
  bool stopping = false;   // shutting down: the sender thread ends once the queue is empty...
  bool abandon = false;    // ...or at once (the broker stayed away)
  std::deque<std::shared_ptr<const Message>> queue;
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

  void on_connect(int rc) {
    if (rc != 0) {
      {
        std::lock_guard lock(mutex);
        refused = rc;
      }
      changed.notify_all();
      spdlog::error("MQTT broker {} refused {}: {}", broker, client_id, mosquitto_connack_string(rc));
      return;
    }
    // Subscribing again on every connection: a clean session forgets subscriptions.
    const std::string filter = prefix + "#";
    int mid = 0;
    const int sub = mosquitto_subscribe(mosq, &mid, filter.c_str(), 1);
    {
      std::lock_guard lock(mutex);
      subscribe_mid = mid;
    }
    if (sub != MOSQ_ERR_SUCCESS) spdlog::error("MQTT subscribe {}: {}", filter, mosquitto_reason(sub));
    bool again = false;
    {
      std::lock_guard lock(mutex);
      again = ever_connected;
      connected = ever_connected = true;
      refused = 0;
      ++stats.connects;
    }
    changed.notify_all();
    if (again) spdlog::info("MQTT: {} connected again to {}", client_id, broker);
  }

  void on_disconnect(int rc) {
    std::uint64_t unconfirmed = 0;
    {
      std::lock_guard lock(mutex);
      if (!connected) return;
      connected = false;
      ++stats.disconnects;
      unconfirmed = in_flight.size();
      stats.unconfirmed += unconfirmed;
      in_flight.clear();
      early.clear();
    }
    changed.notify_all();
    if (rc != 0)
      spdlog::warn("MQTT: {} lost the broker {} ({}); {} message(s) unconfirmed; reconnecting", client_id, broker,
                   mosquitto_reason(rc), unconfirmed);
  }

  // The broker queues a new subscription's retained messages before anything published after its
  // SUBACK: a marker sent to ourselves now arrives after all of them.
  void on_subscribe(int mid) {
    {
      std::lock_guard lock(mutex);
      if (mid != subscribe_mid) return;
    }
    const std::string topic = sync_topic();
    int marker = 0;
    mosquitto_publish(mosq, &marker, topic.c_str(), 0, nullptr, 0, false);
    std::lock_guard lock(mutex);
    marker_mid = marker;  // its on_publish comes later on this (the network) thread
  }

  std::string sync_topic() const { return prefix + "_sync/" + client_id; }

  void on_publish(int mid) {
    {
      std::lock_guard lock(mutex);
      if (mid == marker_mid) return;
      if (in_flight.erase(mid) == 0) early.insert(mid);
    }
    changed.notify_all();
  }

  void on_message(const mosquitto_message& msg) {
    const std::string_view topic = msg.topic ? msg.topic : "";
    if (topic.substr(0, prefix.size() + 6) == prefix + "_sync/") {  // another client's marker, or ours
      if (topic == sync_topic()) {
        {
          std::lock_guard lock(mutex);
          synced = true;
        }
        changed.notify_all();
      }
      return;
    }
    if (msg.retain && !options.resume_retained) {
      std::lock_guard lock(mutex);
      ++stats.retained_skipped;
      return;
    }
    std::string error;
    bool foreign = false;
    auto e = decode_envelope(topic, prefix, std::string_view(static_cast<const char*>(msg.payload), msg.payloadlen),
                             registry, &error, &foreign);
    if (!e) {
      std::uint64_t n = 0;
      {
        std::lock_guard lock(mutex);
        n = foreign ? ++stats.foreign : ++stats.malformed;
      }
      if (worth_logging(n))
        spdlog::warn("MQTT: refused a message on {}: {} ({} so far)", topic, error, n);
      return;
    }
    if (e->sender == client_id) return;  // our own, back from the broker
    if (msg.retain) return on_retained(std::move(*e));
    std::uint64_t gap = 0;
    {
      std::lock_guard lock(mutex);
      auto [it, first] = last_seq.try_emplace(seq_key(*e), e->seq);
      if (!first) {
        if (e->seq <= it->second) {
          ++stats.duplicates;
          return;
        }
        gap = e->seq - it->second - 1;
        it->second = e->seq;
      }
      stats.lost += gap;
      ++stats.received;
    }
    if (gap > 0) spdlog::warn("MQTT: {} message(s) from {} lost before {} #{}", gap, e->sender, e->message.type, e->seq);
    local.publish(std::move(e->message));
  }

  static std::string seq_key(const Envelope& e) { return e.sender + "/" + std::to_string(qos_for(e.message.type)); }

  void on_retained(Envelope e) {
    {
      std::lock_guard lock(mutex);
      auto last = last_seq.find(seq_key(e));
      const bool had_live = last != last_seq.end() && e.seq <= last->second;
      if (had_live || !retained_seen.emplace(seq_key(e), e.seq).second) {
        ++stats.duplicates;  // again after a reconnection, or already had live
        return;
      }
      ++stats.received;
      if (!taken) {
        held[e.message.type] = std::move(e.message);
        return;
      }
    }
    local.publish(std::move(e.message));
  }

  // The sender thread: serializes off the publisher's thread and waits for the broker when it is away.
  void send_loop() {
    std::unique_lock lock(mutex);
    for (;;) {
      auto done = [&] { return abandon || (stopping && queue.empty()); };
      changed.wait(lock, [&] { return done() || (connected && !queue.empty() && in_flight.size() < options.max_in_flight); });
      if (done()) return;
      std::shared_ptr<const Message> m = std::move(queue.front());
      queue.pop_front();
      const int qos = qos_for(m->type);
      const std::uint64_t seq = ++next_seq[qos];
      lock.unlock();
      const std::string topic = prefix + m->type;
      const std::string data = encode_envelope(*m, client_id, seq);
      const bool retain = options.retained.count(m->type) != 0;
      int mid = 0;
      const int rc = mosquitto_publish(mosq, &mid, topic.c_str(), static_cast<int>(data.size()), data.data(), qos, retain);
      lock.lock();
      if (rc == MOSQ_ERR_SUCCESS) {
        ++stats.sent;
        // on_publish may already have run for a fast QoS 0 write; then the id must not stay behind.
        if (early.erase(mid) == 0 && connected) in_flight.insert(mid);
      } else {
        --next_seq[qos];  // not sent: receivers must not count it as lost
        queue.push_front(std::move(m));
        if (rc == MOSQ_ERR_NO_CONN) {
          connected = false;
        } else {
          spdlog::error("MQTT publish {}: {}", topic, mosquitto_reason(rc));
          queue.pop_front();
          ++stats.queue_dropped;
        }
      }
    }
  }
};

MqttBus::MqttBus(MqttBusOptions options, MessageRegistry registry)
    : impl_(std::make_unique<Impl>(std::move(options), std::move(registry))) {
  Impl& s = *impl_;
  const MqttBusOptions& o = s.options;
  if (o.kiosk.empty() || o.kiosk.find_first_of("/+#") != std::string::npos)
    throw MqttError("MQTT bus: kiosk name '" + o.kiosk + "' must be non-empty without '/', '+' or '#'");
  s.prefix = "dubravka/" + o.kiosk + "/";
  s.client_id = o.client_id.empty() ? "dubravka-" + o.kiosk + "-" + std::to_string(::getpid()) + "-" + std::to_string(++g_clients)
                                     : o.client_id;
  s.broker = o.host + ":" + std::to_string(o.port);
  std::call_once(g_lib_init, [] { mosquitto_lib_init(); });
  s.mosq = mosquitto_new(s.client_id.c_str(), true, &s);
  if (!s.mosq) throw MqttError("MQTT bus: cannot create a client: " + mosquitto_reason(MOSQ_ERR_ERRNO));
  auto fail = [&](const std::string& what) {
    mosquitto_destroy(s.mosq);
    s.mosq = nullptr;
    throw MqttError(what);
  };
  mosquitto_int_option(s.mosq, MOSQ_OPT_PROTOCOL_VERSION, MQTT_PROTOCOL_V311);
  mosquitto_int_option(s.mosq, MOSQ_OPT_TCP_NODELAY, 1);  // one message is one small packet: no Nagle delay
  mosquitto_reconnect_delay_set(s.mosq, o.reconnect_min_s, o.reconnect_max_s, true);
  if (!o.username.empty() && mosquitto_username_pw_set(s.mosq, o.username.c_str(), o.password.c_str()) != MOSQ_ERR_SUCCESS)
    fail("MQTT bus: cannot set the username");
  if (!o.ca_file.empty()) {
    const int rc = mosquitto_tls_set(s.mosq, o.ca_file.c_str(), nullptr, nullptr, nullptr, nullptr);
    if (rc != MOSQ_ERR_SUCCESS) fail("MQTT bus: CA certificate " + o.ca_file + ": " + mosquitto_reason(rc));
  }
  mosquitto_connect_callback_set(s.mosq, [](mosquitto*, void* p, int rc) { static_cast<Impl*>(p)->on_connect(rc); });
  mosquitto_disconnect_callback_set(s.mosq, [](mosquitto*, void* p, int rc) { static_cast<Impl*>(p)->on_disconnect(rc); });
  mosquitto_subscribe_callback_set(s.mosq, [](mosquitto*, void* p, int mid, int, const int*) {
    static_cast<Impl*>(p)->on_subscribe(mid);
  });
  mosquitto_publish_callback_set(s.mosq, [](mosquitto*, void* p, int mid) { static_cast<Impl*>(p)->on_publish(mid); });
  mosquitto_message_callback_set(s.mosq, [](mosquitto*, void* p, const mosquitto_message* m) {
    if (m) static_cast<Impl*>(p)->on_message(*m);
  });
  errno = 0;
  const int rc = mosquitto_connect(s.mosq, o.host.c_str(), o.port, o.keepalive_s);
  if (rc == MOSQ_ERR_TLS)
    fail("TLS with the MQTT broker at " + s.broker + " failed: its certificate is not signed by " + o.ca_file +
         ", is not for " + o.host + ", or it has no TLS listener there");
  if (rc != MOSQ_ERR_SUCCESS)
    fail("cannot reach the MQTT broker at " + s.broker + ": " + mosquitto_reason(rc) +
         " (is mosquitto running there? see docs/mqtt.md)");
  if (mosquitto_loop_start(s.mosq) != MOSQ_ERR_SUCCESS) fail("MQTT bus: cannot start the network thread");
  std::unique_lock lock(s.mutex);
  const bool answered = s.changed.wait_for(lock, o.connect_timeout, [&] { return s.connected || s.refused != 0; });
  const int refused = s.refused;
  // Then the retained messages (until our marker is back), so take_retained() finds them all.
  if (s.connected && !s.changed.wait_for(lock, o.connect_timeout, [&] { return s.synced; }))
    spdlog::warn("MQTT: {} did not get its retained messages from {} in time", s.client_id, s.broker);
  lock.unlock();
  if (!answered || refused != 0) {
    mosquitto_disconnect(s.mosq);
    mosquitto_loop_stop(s.mosq, false);  // not forced: a cancelled thread unwinds through the logger
    std::string why = !answered ? "no answer within " + std::to_string(o.connect_timeout.count()) + " ms" +
                                      (o.ca_file.empty() ? " (a TLS listener? then mqtts://)" : "")
                                : std::string(mosquitto_connack_string(refused));
    if (refused == 4 || refused == 5) why += " (check the username and password, and the broker's ACL)";
    fail("the MQTT broker at " + s.broker + " refused kiosk '" + o.kiosk + "': " + why);
  }
  s.sender = std::thread([&s] { s.send_loop(); });
}

MqttBus::~MqttBus() {
  shutdown();
  if (impl_->mosq) mosquitto_destroy(impl_->mosq);
}

bool MqttBus::publish(Message message) {
  Impl& s = *impl_;
  if (s.closed.load(std::memory_order_acquire)) return s.local.publish(std::move(message));  // counted as rejected
  if (!s.options.local_only.count(message.type)) {
    // Queued before local delivery: an inline handler publishing in reply must not overtake it.
    auto copy = std::make_shared<const Message>(message);
    std::uint64_t dropped = 0;
    bool connected = false;
    {
      std::lock_guard lock(s.mutex);
      if (s.queue.size() >= s.options.queue_capacity) {
        s.queue.pop_front();
        dropped = ++s.stats.queue_dropped;
      }
      s.queue.push_back(std::move(copy));
      s.high_water = std::max(s.high_water, s.queue.size());
      connected = s.connected;
    }
    s.changed.notify_all();
    if (dropped && worth_logging(dropped))
      spdlog::warn("MQTT: outgoing queue full ({} messages, broker {} {}): {} dropped so far", s.options.queue_capacity,
                   s.broker, connected ? "slow" : "away", dropped);
  }
  return s.local.publish(std::move(message));
}

Subscription MqttBus::subscribe(const std::string& pattern, Handler handler, SubscribeOptions options) {
  return impl_->local.subscribe(pattern, std::move(handler), std::move(options));
}

std::size_t MqttBus::take_retained() {
  Impl& s = *impl_;
  std::vector<Message> held;
  {
    std::lock_guard lock(s.mutex);
    if (s.taken) return 0;
    s.taken = true;
    for (auto& [type, m] : s.held) held.push_back(std::move(m));
    s.held.clear();
  }
  std::stable_sort(held.begin(), held.end(), [](const Message& a, const Message& b) { return a.origin < b.origin; });
  for (auto& m : held) s.local.publish(std::move(m));
  return held.size();
}

void MqttBus::end_of_stream(const std::string& source) { impl_->local.end_of_stream(source); }

void MqttBus::shutdown() {
  Impl& s = *impl_;
  if (s.closed.exchange(true)) return;
  s.local.shutdown();  // local handlers finish (what they publish now is refused, as on the LocalBus)
  {
    std::unique_lock lock(s.mutex);
    s.stopping = true;
    s.changed.notify_all();
    // A broker that is away gets a few seconds to come back for what is still queued.
    s.changed.wait_for(lock, std::chrono::seconds(3), [&] { return s.queue.empty(); });
    s.abandon = true;
  }
  s.changed.notify_all();
  if (s.sender.joinable()) s.sender.join();
  {
    std::unique_lock lock(s.mutex);
    s.changed.wait_for(lock, std::chrono::seconds(2), [&] { return s.in_flight.empty() || !s.connected; });
    if (!s.queue.empty()) {
      s.stats.queue_dropped += s.queue.size();
      spdlog::warn("MQTT: {} message(s) never sent: the broker {} is away", s.queue.size(), s.broker);
      s.queue.clear();
    }
  }
  mosquitto_disconnect(s.mosq);
  mosquitto_loop_stop(s.mosq, false);
  std::lock_guard lock(s.mutex);
  s.connected = false;
}

BusStats MqttBus::stats() const {
  const Impl& s = *impl_;
  BusStats out = s.local.stats();
  std::lock_guard lock(s.mutex);
  SubscriptionStats sent;
  sent.name = "mqtt out " + s.broker;
  sent.pattern = s.prefix + "#";
  sent.delivered = s.stats.sent;
  sent.dropped = s.stats.queue_dropped;
  sent.queued = s.queue.size();
  sent.high_water = s.high_water;
  out.subscriptions.push_back(sent);
  SubscriptionStats received;
  received.name = "mqtt in " + s.broker;
  received.pattern = s.prefix + "#";
  received.delivered = s.stats.received;
  received.dropped = s.stats.lost;
  out.subscriptions.push_back(received);
  return out;
}

MqttStats MqttBus::mqtt_stats() const {
  std::lock_guard lock(impl_->mutex);
  MqttStats out = impl_->stats;
  out.connected = impl_->connected;
  return out;
}

const std::string& MqttBus::prefix() const { return impl_->prefix; }
const std::string& MqttBus::client_id() const { return impl_->client_id; }

}  // namespace dubravka::mqtt
