#include "bus_option.hpp"

#include <iostream>
#include <ostream>

#include "dubravka/core/local_bus.hpp"
#include "dubravka/mqtt/mqtt_bus.hpp"

namespace dubravka::app {

std::unique_ptr<Bus> make_bus(const std::string& spec, bool replay) {
  if (spec.empty() || spec == "local") return std::make_unique<LocalBus>();
  mqtt::MqttBusOptions options = mqtt::parse_bus_url(spec);
  options.resume_retained = !replay;
  return std::make_unique<mqtt::MqttBus>(std::move(options));
}

std::unique_ptr<Bus> make_bus_or_say(const std::string& spec, bool replay, const std::string& who) {
  try {
    return make_bus(spec, replay);
  } catch (const std::exception& e) {
    std::cerr << who << ": --bus: " << e.what() << "\n";
    return nullptr;
  }
}

void take_retained(Bus& bus) {
  if (auto* m = dynamic_cast<mqtt::MqttBus*>(&bus)) m->take_retained();
}

void print_bus_transport(const Bus& bus, std::ostream& out) {
  const auto* m = dynamic_cast<const mqtt::MqttBus*>(&bus);
  if (!m) return;
  const mqtt::MqttStats s = m->mqtt_stats();
  out << "mqtt: " << s.sent << " sent on " << m->prefix() << "#, " << s.received << " received from other clients, "
      << s.lost << " lost, " << s.queue_dropped << " dropped from the outgoing queue, " << s.connects
      << " connection(s)\n";
}

}  // namespace dubravka::app
