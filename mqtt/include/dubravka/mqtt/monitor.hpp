#pragma once
// What a dashboard sees of the kiosks on one broker: each kiosk's last health and current users (the
// retained kiosk.health and input.users of dubravka/<kiosk>/) and its components' clock offsets
// (split.clock), as they arrive. `dubravka monitor` draws it in a terminal.
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "dubravka/mqtt/mqtt_bus.hpp"

namespace dubravka::mqtt {

struct KioskState {
  nlohmann::json health;  // the kiosk.health payload (null: none yet)
  std::int64_t health_ns = 0;  // its creation time on the kiosk's clock
  nlohmann::json users;   // the input.users payload (null: none yet)
  std::int64_t users_ns = 0;
  std::map<std::string, nlohmann::json> clocks;  // split.clock payloads by component
};

class MqttMonitor {
 public:
  // `options.kiosk` empty: every kiosk on the broker; else that one. Connects and waits for the
  // broker's answer; throws MqttError with the reason (refused, unreachable, TLS).
  explicit MqttMonitor(MqttBusOptions options);
  ~MqttMonitor();
  MqttMonitor(const MqttMonitor&) = delete;
  MqttMonitor& operator=(const MqttMonitor&) = delete;

  // True once the broker has sent every retained message (waits up to `timeout`).
  bool wait_synced(std::chrono::milliseconds timeout);
  std::map<std::string, KioskState> kiosks() const;
  std::uint64_t refused() const;  // messages that were not envelopes of their topic's type

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// The kiosks as text, one block per kiosk; ages from `now_ns` (the same clock as the messages' creation).
std::string monitor_text(const std::map<std::string, KioskState>& kiosks, std::int64_t now_ns);

}  // namespace dubravka::mqtt
