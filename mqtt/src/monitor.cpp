#include "dubravka/mqtt/monitor.hpp"

#include <unistd.h>

#include <cmath>
#include <condition_variable>
#include <mutex>
#include <sstream>

#include <fmt/format.h>

#include "mqtt_bus_impl.hpp"

namespace dubravka::mqtt {

using nlohmann::json;

struct MqttMonitor::Impl {
  MqttBusOptions options;
  mosquitto* mosq = nullptr;
  std::string broker, marker;
  mutable std::mutex mutex;
  std::condition_variable changed;
  bool connected = false, synced = false;
  int refused_code = 0;
  int sub_mid = -1;
  std::uint64_t refused = 0;
  std::map<std::string, KioskState> kiosks;

  void on_message(const mosquitto_message& m) {
    const std::string topic = m.topic ? m.topic : "";
    if (topic == marker) {
      std::lock_guard lock(mutex);
      synced = true;
      changed.notify_all();
      return;
    }
    // dubravka/<kiosk>/<type>
    const auto a = topic.find('/'), b = topic.find('/', a + 1);
    if (a == std::string::npos || b == std::string::npos) return;
    const std::string kiosk = topic.substr(a + 1, b - a - 1), type = topic.substr(b + 1);
    const json j = json::parse(static_cast<const char*>(m.payload), static_cast<const char*>(m.payload) + m.payloadlen,
                               nullptr, false);
    std::lock_guard lock(mutex);
    if (!j.is_object() || j.value("type", std::string()) != type || !j.contains("payload")) {
      ++refused;
      return;
    }
    KioskState& k = kiosks[kiosk];
    const std::int64_t created = j.value("created_ns", std::int64_t{0});
    if (type == "kiosk.health") {
      k.health = j["payload"];
      k.health_ns = created;
    } else if (type == "input.users") {
      k.users = j["payload"];
      k.users_ns = created;
    } else if (type == "split.clock") {
      k.clocks[j["payload"].value("from", std::string("?"))] = j["payload"];
    }
    changed.notify_all();
  }
};

MqttMonitor::MqttMonitor(MqttBusOptions o) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.options = std::move(o);
  s.broker = s.options.host + ":" + std::to_string(s.options.port);
  const std::string id = "dubravka-monitor-" + std::to_string(::getpid());
  s.marker = "dubravka/_monitor/_sync/" + id;
  mosquitto_lib_init();
  s.mosq = mosquitto_new(id.c_str(), true, &s);
  if (!s.mosq) throw MqttError("MQTT monitor: cannot create a client");
  mosquitto_int_option(s.mosq, MOSQ_OPT_PROTOCOL_VERSION, MQTT_PROTOCOL_V311);
  if (!s.options.username.empty()) mosquitto_username_pw_set(s.mosq, s.options.username.c_str(), s.options.password.c_str());
  if (!s.options.ca_file.empty()) mosquitto_tls_set(s.mosq, s.options.ca_file.c_str(), nullptr, nullptr, nullptr, nullptr);
  mosquitto_connect_callback_set(s.mosq, [](mosquitto* m, void* p, int rc) {
    auto& s = *static_cast<Impl*>(p);
    if (rc == 0) {
      const std::string k = s.options.kiosk.empty() ? "+" : s.options.kiosk;
      std::string health = "dubravka/" + k + "/kiosk.health", users = "dubravka/" + k + "/input.users",
                        clock = "dubravka/" + k + "/split.clock";
      char* topics[] = {health.data(), users.data(), clock.data(), s.marker.data()};
      int mid = 0;
      mosquitto_subscribe_multiple(m, &mid, 4, topics, 1, 0, nullptr);
      std::lock_guard lock(s.mutex);
      s.sub_mid = mid;
      s.connected = true;
    } else {
      std::lock_guard lock(s.mutex);
      s.refused_code = rc;
    }
    s.changed.notify_all();
  });
  mosquitto_subscribe_callback_set(s.mosq, [](mosquitto* m, void* p, int mid, int, const int*) {
    auto& s = *static_cast<Impl*>(p);
    {
      std::lock_guard lock(s.mutex);
      if (mid != s.sub_mid) return;
    }
    // After our SUBACK the broker has queued every retained message for us: this marker comes after them.
    mosquitto_publish(m, nullptr, s.marker.c_str(), 0, nullptr, 0, false);
  });
  mosquitto_message_callback_set(s.mosq, [](mosquitto*, void* p, const mosquitto_message* m) {
    if (m) static_cast<Impl*>(p)->on_message(*m);
  });
  const int rc = mosquitto_connect(s.mosq, s.options.host.c_str(), s.options.port, s.options.keepalive_s);
  if (rc != MOSQ_ERR_SUCCESS) {
    mosquitto_destroy(s.mosq);
    s.mosq = nullptr;
    throw MqttError("cannot reach the MQTT broker at " + s.broker + ": " + mosquitto_reason(rc) +
                    " (is mosquitto running there? see docs/mqtt.md)");
  }
  mosquitto_loop_start(s.mosq);
  std::unique_lock lock(s.mutex);
  s.changed.wait_for(lock, s.options.connect_timeout, [&] { return s.connected || s.refused_code != 0; });
  if (!s.connected) {
    const int code = s.refused_code;
    lock.unlock();
    mosquitto_disconnect(s.mosq);
    mosquitto_loop_stop(s.mosq, false);
    mosquitto_destroy(s.mosq);
    s.mosq = nullptr;
    throw MqttError("the MQTT broker at " + s.broker + " refused the monitor: " +
                    (code ? std::string(mosquitto_connack_string(code)) + " (check the username and password, and the ACL)"
                          : "no answer"));
  }
}

MqttMonitor::~MqttMonitor() {
  if (!impl_->mosq) return;
  mosquitto_disconnect(impl_->mosq);
  mosquitto_loop_stop(impl_->mosq, false);
  mosquitto_destroy(impl_->mosq);
}

bool MqttMonitor::wait_synced(std::chrono::milliseconds timeout) {
  std::unique_lock lock(impl_->mutex);
  return impl_->changed.wait_for(lock, timeout, [&] { return impl_->synced; });
}

std::map<std::string, KioskState> MqttMonitor::kiosks() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->kiosks;
}

std::uint64_t MqttMonitor::refused() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->refused;
}

namespace {


std::string age(std::int64_t then_ns, std::int64_t now_ns) {
  if (then_ns == 0) return "";
  const double s = static_cast<double>(now_ns - then_ns) / 1e9;
  return s < 0 ? " [now]" : " [" + fmt::format("{:.0f}", s) + " s ago]";
}

std::string users_line(const json& u) {
  if (u.is_null()) return "unknown (no input.users yet)";
  std::string out = std::to_string(u.value("count", 0));
  std::string areas;
  for (const json& a : u.value("users", json::array())) {
    std::string what = a.value("present", false) ? "present" : a.value("observer", false) ? "someone watching" : "empty";
    const std::string att = a.value("attention", std::string());
    if (a.value("present", false) && !att.empty()) what += ", attention " + att;
    areas += (areas.empty() ? "" : "; ") + a.value("area", std::string("?")) + ": " + what;
  }
  return out + (areas.empty() ? "" : " (" + areas + ")");
}

std::string health_line(const json& h) {
  if (h.is_null()) return "unknown (no kiosk.health yet)";
  std::string out;
  for (const json& c : h.value("cameras", json::array()))
    out += fmt::format("camera {} {:.1f} fps {}; ", c.value("id", std::string()), c.value("fps", 0.0), c.value("state", std::string()));
  for (const json& m : h.value("microphones", json::array()))
    out += fmt::format("mic {} {:.1f} dBFS {}; ", m.value("id", std::string()), m.value("level_db", -120.0), m.value("state", std::string()));
  out += fmt::format("recognizer {}; realizer queue {}; poses {:.1f}/s; {:.1f} MB", h.value("recognizer", std::string("?")),
                     h.value("realizer_queue", 0), h.value("pose_fps", 0.0), h.value("rss_mb", 0.0));
  return out;
}

}  // namespace

std::string monitor_text(const std::map<std::string, KioskState>& kiosks, std::int64_t now_ns) {
  std::ostringstream out;
  if (kiosks.empty()) out << "no kiosk on this broker yet\n";
  for (const auto& [name, k] : kiosks) {
    out << "kiosk " << name << "\n";
    out << "  users:  " << users_line(k.users) << age(k.users_ns, now_ns) << "\n";
    out << "  health: " << health_line(k.health) << age(k.health_ns, now_ns) << "\n";
    std::string faults, stalled;
    if (k.health.is_object()) {
      for (const json& f : k.health.value("faults", json::array())) faults += (faults.empty() ? "" : "; ") + f.get<std::string>();
      for (const json& f : k.health.value("stalled", json::array())) stalled += (stalled.empty() ? "" : "; ") + f.get<std::string>();
      out << "  faults: " << (faults.empty() ? "none" : faults) << (stalled.empty() ? "" : "; stalled: " + stalled) << "\n";
    }
    for (const auto& [from, c] : k.clocks) {
      const json peers = c.value("peers", json::object());
      for (const auto& [peer, e] : peers.items())
        out << fmt::format("  clock:  {} -> {} {:+.2f} ms (round trip {:.2f} ms)\n", from, peer, e.value("offset_ms", 0.0),
                           e.value("rtt_ms", 0.0));
    }
  }
  return out.str();
}

}  // namespace dubravka::mqtt
