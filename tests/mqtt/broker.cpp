#include "broker.hpp"

#include "dubravka/core/behaviour_messages.hpp"
#include "dubravka/core/mosquitto.hpp"
#include "dubravka/mqtt/split_messages.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <thread>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace dubravka::testing {

Broker::Broker(Options options) : options_(std::move(options)) {
  std::string templ = (std::filesystem::temp_directory_path() / "dubravka-mqtt-XXXXXX").string();
  if (!::mkdtemp(templ.data())) throw std::runtime_error("cannot make a temporary folder");
  dir_ = templ;
  port_ = core::free_loopback_port();
  if (port_ == 0) throw std::runtime_error("no free port on 127.0.0.1");
  std::ofstream conf(dir_ / "mosquitto.conf");
  conf << "listener " << port_ << " 127.0.0.1\n"
       << "set_tcp_nodelay true\n"
       << "persistence false\n"
       << "max_queued_messages 100000\n";
  // Started as root, mosquitto becomes user mosquitto, who cannot read this owner-only folder.
  if (::geteuid() == 0) conf << "user root\n";
  if (!options_.tls_script.empty()) {
    const std::string cmd = "sh '" + options_.tls_script + "' '" + certs().string() + "'";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("cannot make the test certificates: " + cmd);
    conf << "cafile " << (certs() / "ca.crt").string() << "\ncertfile " << (certs() / "server.crt").string()
         << "\nkeyfile " << (certs() / "server.key").string() << "\n";
  }
  if (options_.password) {
    const std::string cmd = "mosquitto_passwd -b -c '" + (dir_ / "passwd").string() + "' '" + options_.user + "' '" +
                            options_.pass + "' >/dev/null 2>&1";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("mosquitto_passwd failed");
    conf << "allow_anonymous false\npassword_file " << (dir_ / "passwd").string() << "\n";
  } else {
    conf << "allow_anonymous true\n";
  }
  conf.close();
  start();
}

Broker::~Broker() {
  stop();
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

void Broker::start() {
  if (pid_ > 0) return;
  pid_ = core::start_mosquitto(dir_ / "mosquitto.conf", dir_ / "mosquitto.log", port_);
}

void Broker::stop() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGTERM);
  int status = 0;
  ::waitpid(pid_, &status, 0);
  pid_ = -1;
}

std::string Broker::url(const std::string& kiosk) const {
  return "mqtt://127.0.0.1:" + std::to_string(port_) + "/" + kiosk;
}

mqtt::MqttBusOptions Broker::client(const std::string& kiosk) const {
  mqtt::MqttBusOptions o;
  o.port = port_;
  o.kiosk = kiosk;
  if (options_.password) {
    o.username = options_.user;
    o.password = options_.pass;
  }
  if (!options_.tls_script.empty()) o.ca_file = (certs() / "ca.crt").string();
  o.reconnect_min_s = 1;
  o.reconnect_max_s = 1;
  return o;
}

std::string Broker::log() const {
  std::ifstream in(dir_ / "mosquitto.log");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

Subscription Collector::collect(Bus& bus) {
  SubscribeOptions inline_options;
  inline_options.delivery = Delivery::Inline;
  return bus.subscribe("*", handler(), inline_options);
}

Handler Collector::handler() {
  return [this](const Message& m) {
    {
      std::lock_guard lock(mutex_);
      got_.push_back(m);
    }
    arrived_.notify_all();
  };
}

bool Collector::wait_for(std::size_t n, std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  return arrived_.wait_for(lock, timeout, [&] { return got_.size() >= n; });
}

std::vector<Message> Collector::messages() const {
  std::lock_guard lock(mutex_);
  return got_;
}

std::size_t Collector::size() const {
  std::lock_guard lock(mutex_);
  return got_.size();
}

pid_t component_pid(const std::string& name, const std::string& bus) {
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    std::ifstream in(entry.path() / "cmdline");
    std::string cmdline((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
    if (cmdline.find("component " + name + " --bus " + bus + " ") != std::string::npos) {
      try {
        return static_cast<pid_t>(std::stol(entry.path().filename().string()));
      } catch (const std::exception&) {
      }
    }
  }
  return -1;
}

bool greeting_heard(const Broker& broker, const std::string& kiosk) {
  mqtt::MqttBusOptions far = broker.client(kiosk);
  far.resume_retained = false;
  mqtt::MqttBus listener(far, mqtt::split_registry());
  std::atomic<bool> greeted{false};
  SubscribeOptions now;
  now.delivery = Delivery::Inline;
  auto sub = listener.subscribe("dialogue.utterance", [&](const Message& m) {
    if (const auto* u = m.get<Utterance>(); u && u->text.find("Hello and welcome") != std::string::npos) greeted = true;
  }, now);
  for (int i = 0; i < 1800 && !greeted; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  sub.unsubscribe();
  listener.shutdown();
  return greeted;
}

}  // namespace dubravka::testing
