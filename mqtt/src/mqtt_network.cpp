#include <spdlog/spdlog.h>

#include "mqtt_bus_impl.hpp"

namespace dubravka::mqtt {

void MqttBus::Impl::on_connect(int rc) {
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
  if (again) spdlog::warn("MQTT: {} connected again to {}", client_id, broker);  // a recovery: in the journal too
}

void MqttBus::Impl::on_disconnect(int rc) {
  std::uint64_t unconfirmed = 0;
  {
    std::lock_guard lock(mutex);
    if (!ever_connected && refused == 0 && closed_early == 0) closed_early = rc == 0 ? MOSQ_ERR_CONN_LOST : rc;
    if (!connected) {
      changed.notify_all();
      return;
    }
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

void MqttBus::Impl::on_subscribe(int mid) {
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

std::string MqttBus::Impl::sync_topic() const { return prefix + "_sync/" + client_id; }

void MqttBus::Impl::on_publish(int mid) {
  {
    std::lock_guard lock(mutex);
    if (mid == marker_mid) return;
    if (in_flight.erase(mid) == 0) early.insert(mid);
  }
  changed.notify_all();
}

void MqttBus::Impl::on_message(const mosquitto_message& msg) {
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
  if (msg.payloadlen == 0) return;  // a retained message cleared (MqttBus::clear_retained_at_shutdown)
  if (msg.retain && !options.resume_retained && !options.resume_always.count(topic.substr(prefix.size()))) {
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

std::string MqttBus::Impl::seq_key(const Envelope& e) { return e.sender + "/" + std::to_string(qos_for(e.message.type)); }

void MqttBus::Impl::on_retained(Envelope e) {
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

void MqttBus::Impl::send_loop() {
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

}  // namespace dubravka::mqtt
