#pragma once
// A real Mosquitto broker for the tests: its own process on 127.0.0.1, a free port, a temporary
// configuration (anonymous, or a password file), stopped and started again at will.
#include <sys/types.h>

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include "dubravka/core/bus.hpp"
#include "dubravka/mqtt/mqtt_bus.hpp"

namespace dubravka::testing {

class Broker {
 public:
  struct Options {
    bool password = false;  // refuse anonymous clients; one user below
    std::string user = "kiosk";
    std::string pass = "s3cret";
    // Non-empty: TLS only, with certificates this script makes in the broker's folder (make_test_certs.sh).
    std::string tls_script;
  };
  Broker() : Broker(Options{}) {}
  explicit Broker(Options options);
  ~Broker();
  Broker(const Broker&) = delete;
  Broker& operator=(const Broker&) = delete;

  void start();  // on the same port as before
  void stop();   // SIGTERM, waits for the process
  int port() const { return port_; }
  std::string url(const std::string& kiosk) const;
  // Client options for `kiosk` on this broker (with the password when it asks for one); quick reconnects.
  mqtt::MqttBusOptions client(const std::string& kiosk) const;
  const std::filesystem::path& dir() const { return dir_; }
  std::string log() const;
  std::filesystem::path certs() const { return dir_ / "certs"; }

 private:
  Options options_;
  std::filesystem::path dir_;
  int port_ = 0;
  pid_t pid_ = -1;
};

// Messages delivered to a subscription, with waiting.
class Collector {
 public:
  Handler handler();
  // Collects every message of `bus`, delivered inline (in the bus's own thread, in order).
  Subscription collect(Bus& bus);
  // True when at least `n` messages arrived within `timeout`.
  bool wait_for(std::size_t n, std::chrono::milliseconds timeout = std::chrono::seconds(5));
  std::vector<Message> messages() const;
  std::size_t size() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable arrived_;
  std::vector<Message> got_;
};

// The process of `dubravka component NAME` on this kiosk's bus, or -1.
pid_t component_pid(const std::string& name, const std::string& bus);
// Waits (up to 3 minutes) until the greeting has been said on this kiosk's broker (a far client hears its
// utterance), so a fault comes mid-session however slowly the components start on a loaded machine.
bool greeting_heard(const Broker& broker, const std::string& kiosk);

}  // namespace dubravka::testing
