#pragma once
// `--bus local | mqtt://host:port/kiosk-name`: which bus the pipeline of one command runs on.
#include <iosfwd>
#include <memory>
#include <string>

#include "dubravka/core/bus.hpp"

namespace dubravka::app {

// The in-process bus for "" and "local", else the MQTT bridge (mqtt/mqtt_bus.hpp). `replay`: retained
// messages on the broker are not taken (a replay depends on its recording only). Throws
// std::runtime_error with the reason when the address is malformed or the broker refuses or is away.
std::unique_ptr<Bus> make_bus(const std::string& spec, bool replay);
// The same for a command: on failure prints "<who>: --bus: <reason>" and returns null (exit 2).
std::unique_ptr<Bus> make_bus_or_say(const std::string& spec, bool replay, const std::string& who);

// On the MQTT bus: the broker's retained messages (the last users, grammar, health) published now that
// the components have subscribed, so a restarted kiosk resumes where it was. Nothing on the local bus.
void take_retained(Bus& bus);

// One line on the MQTT traffic ("mqtt: ...") when `bus` is the MQTT bridge; nothing otherwise.
void print_bus_transport(const Bus& bus, std::ostream& out);

inline constexpr const char* kBusOptionHelp =
    "Bus: 'local' (in-process, the default) or mqtt://[user@]host[:port]/kiosk-name (password in "
    "DUBRAVKA_MQTT_PASSWORD; mqtts:// with DUBRAVKA_MQTT_CA for TLS; docs/mqtt.md)";

}  // namespace dubravka::app
