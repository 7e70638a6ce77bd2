#include "dubravka/mqtt/mqtt_bus.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <string_view>

#include <spdlog/spdlog.h>

#include "mqtt_bus_impl.hpp"

namespace dubravka::mqtt {

namespace {

std::once_flag g_lib_init;
std::atomic<int> g_clients{0};  // several buses in one process need distinct client ids

}  // namespace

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
  // A TLS handshake that fails on the network thread (a certificate not signed by our CA) reaches no
  // callback but the log in libmosquitto 2.0: taken as the connection closed early, as it is.
  mosquitto_log_callback_set(s.mosq, [](mosquitto*, void* p, int level, const char* text) {
    if (!(level & MOSQ_LOG_ERR) || !text || std::string_view(text).find("OpenSSL Error") == std::string_view::npos) return;
    auto& impl = *static_cast<Impl*>(p);
    {
      std::lock_guard lock(impl.mutex);
      if (impl.ever_connected || impl.closed_early != 0) return;
      impl.closed_early = MOSQ_ERR_TLS;
    }
    impl.changed.notify_all();
  });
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
  const bool answered =
      s.changed.wait_for(lock, o.connect_timeout, [&] { return s.connected || s.refused != 0 || s.closed_early != 0; });
  const int refused = s.refused;
  const int closed_early = s.closed_early;
  // Then the retained messages (until our marker is back), so take_retained() finds them all.
  if (s.connected && !s.changed.wait_for(lock, o.connect_timeout, [&] { return s.synced; }))
    spdlog::warn("MQTT: {} did not get its retained messages from {} in time", s.client_id, s.broker);
  lock.unlock();
  if (closed_early != 0) {  // e.g. a TLS handshake that failed after the TCP connection
    mosquitto_disconnect(s.mosq);
    mosquitto_loop_stop(s.mosq, false);
    fail(o.ca_file.empty() ? "the MQTT broker at " + s.broker + " closed the connection before answering (" +
                                 mosquitto_reason(closed_early) + "; a TLS listener? then mqtts://)"
                           : "TLS with the MQTT broker at " + s.broker + " failed (" + mosquitto_reason(closed_early) +
                                 "): its certificate is not signed by " + o.ca_file + " or is not for " + o.host);
  }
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
    // What is queued is sent while the broker is there and takes it (up to 30 s without progress on a
    // loaded machine); a broker that is away gets 3 s to come back for it. Only waits that time out count:
    // every message written wakes this loop, and counting wake-ups gave up a burst after 300 of them.
    std::size_t left = s.queue.size();
    for (int still_ms = 0, away_ms = 0; !s.queue.empty() && still_ms < 30000 && away_ms < 3000;) {
      const bool timed_out = s.changed.wait_for(lock, std::chrono::milliseconds(100)) == std::cv_status::timeout;
      if (s.queue.size() < left) {
        left = s.queue.size();
        still_ms = 0;
      } else if (timed_out) {
        still_ms += 100;
      }
      away_ms = s.connected ? 0 : away_ms + (timed_out ? 100 : 0);
    }
    s.abandon = true;
  }
  s.changed.notify_all();
  if (s.sender.joinable()) s.sender.join();
  std::vector<std::string> clear;
  {
    std::lock_guard lock(s.mutex);
    if (s.connected && s.queue.empty()) clear = s.clear_at_end;  // after our last message of that type
  }
  for (const std::string& type : clear) {
    int mid = 0;
    if (mosquitto_publish(s.mosq, &mid, (s.prefix + type).c_str(), 0, nullptr, 1, true) != MOSQ_ERR_SUCCESS) continue;
    std::lock_guard lock(s.mutex);
    if (s.early.erase(mid) == 0 && s.connected) s.in_flight.insert(mid);
  }
  {
    std::unique_lock lock(s.mutex);
    // Then what libmosquitto holds: QoS 0 not yet written, QoS 1 not yet acknowledged.
    s.changed.wait_for(lock, std::chrono::seconds(10), [&] { return s.in_flight.empty() || !s.connected; });
    if (!s.in_flight.empty()) {
      s.stats.unconfirmed += s.in_flight.size();
      spdlog::warn("MQTT: {} message(s) unconfirmed by the broker {} at shutdown", s.in_flight.size(), s.broker);
      s.in_flight.clear();
    }
    if (!s.queue.empty()) {
      s.stats.queue_dropped += s.queue.size();
      spdlog::warn("MQTT: {} message(s) never sent: the broker {} is away", s.queue.size(), s.broker);
      s.queue.clear();
    }
  }
  // A QoS 0 message counts as sent once written to our socket. Our own messages come back to us, and
  // closing a socket with some of them unread resets the connection: the broker drops what it has not
  // read from us yet (the last messages of a replay never reached the far clients). A QoS 1 marker's
  // acknowledgement says the broker has read everything before it (one TCP stream, read in order).
  bool connected = false;
  {
    std::lock_guard lock(s.mutex);
    connected = s.connected;
  }
  if (connected) {
    const std::string topic = s.sync_topic();
    int mid = 0;
    if (mosquitto_publish(s.mosq, &mid, topic.c_str(), 0, nullptr, 1, false) == MOSQ_ERR_SUCCESS) {
      std::unique_lock lock(s.mutex);
      if (!s.changed.wait_for(lock, std::chrono::seconds(10), [&] { return s.early.count(mid) != 0 || !s.connected; }))
        spdlog::warn("MQTT: the broker {} did not confirm it read our last messages", s.broker);
      s.early.erase(mid);
    }
  }
  mosquitto_disconnect(s.mosq);
  mosquitto_loop_stop(s.mosq, false);
  std::lock_guard lock(s.mutex);
  s.connected = false;
}

void MqttBus::clear_retained_at_shutdown(std::string type) {
  std::lock_guard lock(impl_->mutex);
  impl_->clear_at_end.push_back(std::move(type));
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
