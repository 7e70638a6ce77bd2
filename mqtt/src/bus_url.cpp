// The bus address on the command line, and the QoS of each message type.
#include <cstdlib>
#include <regex>

#include "dubravka/mqtt/mqtt_bus.hpp"

namespace dubravka::mqtt {

namespace {

const char* env(const char* name) {
  const char* v = std::getenv(name);
  return v && *v ? v : nullptr;
}

}  // namespace

MqttBusOptions parse_bus_url(const std::string& url) {
  // scheme, optional user[:password]@, host (name, IPv4 or [IPv6]), optional :port, /kiosk
  static const std::regex re(R"(^(mqtts?)://(?:([^:@/]+)(?::([^@/]*))?@)?(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9.-]+)(?::([0-9]{1,5}))?/([A-Za-z0-9_-]+)$)");
  std::smatch m;
  if (!std::regex_match(url, m, re))
    throw MqttError("bad bus address '" + url + "': expected mqtt://[user[:password]@]host[:port]/kiosk-name "
                    "(kiosk name of letters, digits, '-' and '_')");
  MqttBusOptions o;
  const bool tls = m[1] == "mqtts";
  o.host = m[4].str();
  if (o.host.front() == '[') o.host = o.host.substr(1, o.host.size() - 2);
  o.port = tls ? 8883 : 1883;
  if (m[5].matched) {
    o.port = std::stoi(m[5].str());
    if (o.port < 1 || o.port > 65535) throw MqttError("bad bus address '" + url + "': port out of range");
  }
  o.kiosk = m[6].str();
  o.username = m[2].str();
  o.password = m[3].str();
  if (!m[3].matched)
    if (const char* p = env("DUBRAVKA_MQTT_PASSWORD")) o.password = p;
  if (tls) {
    const char* ca = env("DUBRAVKA_MQTT_CA");
    if (!ca) throw MqttError("bus address '" + url + "': mqtts:// needs the broker's CA certificate in DUBRAVKA_MQTT_CA");
    o.ca_file = ca;
  }
  return o;
}

int qos_for(std::string_view type) {
  // Streams: a lost sample is replaced by the next one within milliseconds, so no acknowledgement.
  static constexpr std::string_view kStreams[] = {"input.camera.frame", "input.audio.block", "output.audio.block",
                                                  "input.motion.area",  "input.face.orientation", "realizer.pose",
                                                  "input.speech.activity"};
  for (auto s : kStreams)
    if (type == s) return 0;
  return 1;  // dialogue, BML, feedback, recognition, users, health: each one matters
}

}  // namespace dubravka::mqtt
