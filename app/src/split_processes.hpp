#pragma once
// `--split`: the kiosk's components as child processes on this machine (docs/mqtt.md): a private
// Mosquitto on loopback when no broker is given, and a supervisor that restarts a component that
// dies (with backoff, logged) and stops them all cleanly.
#include <sys/types.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "dubravka/core/bus.hpp"
#include "dubravka/kiosk/kiosk_view.hpp"
#include "dubravka/mqtt/mqtt_bus.hpp"

namespace dubravka::app {

// mosquitto on 127.0.0.1 on a free port, with a temporary configuration (anonymous, loopback only,
// no persistence, Nagle off); stopped when destroyed. Throws std::runtime_error with the reason.
class PrivateBroker {
 public:
  PrivateBroker();
  ~PrivateBroker();
  PrivateBroker(const PrivateBroker&) = delete;
  PrivateBroker& operator=(const PrivateBroker&) = delete;
  int port() const { return port_; }

 private:
  std::filesystem::path dir_;
  int port_ = 0;
  pid_t pid_ = -1;
};

class Supervisor {
 public:
  struct Child {
    std::string name;
    std::vector<std::string> argv;  // argv[0]: the executable
    pid_t pid = -1;
    int restarts = 0;
    bool finished = false;  // exited 0: its work is done, not restarted
    std::chrono::steady_clock::time_point restart_at{};
    std::chrono::milliseconds backoff{500};
  };
  Supervisor() = default;
  ~Supervisor();  // stop()
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  // Starts the child now and watches it: an exit other than 0 (or a signal) restarts it after a backoff
  // (0.5 s doubling to 8 s), at most `max_restarts` times.
  void start(std::string name, std::vector<std::string> argv);
  // SIGTERM to each running child, SIGKILL after `grace`; waits for them.
  void stop(std::chrono::milliseconds grace = std::chrono::seconds(5));
  // The running child's process id (-1 when it is not running).
  pid_t pid(const std::string& name) const;
  int restarts(const std::string& name) const;
  bool all_finished() const;
  // A child that failed more than max_restarts times, or "".
  std::string given_up() const;
  int max_restarts = 5;

 private:
  void watch();
  void launch(Child& c);
  mutable std::mutex mutex_;
  std::vector<Child> children_;
  std::atomic<bool> stopping_{false};
  std::string given_up_;
  std::thread watcher_;
};

// This executable (/proc/self/exe), for the children.
std::string self_executable();

// A number for a child's command line: 15, not 15.000000.
std::string plain_number(double v);

// The supervising process's own link to the components' broker: the broker of `bus` ("" or "local": a
// private one, its kiosk `private_kiosk`), this process's client `dubravka-<kiosk>-<role>`, no retained
// messages taken. Throws std::exception with the reason.
struct SplitBus {
  std::unique_ptr<PrivateBroker> broker;
  std::string url;
  std::unique_ptr<mqtt::MqttBus> bus;
};
SplitBus open_split_bus(const std::string& bus, const std::string& private_kiosk, const std::string& role);
// The same, or nullopt after printing "<who>: <reason>".
std::optional<SplitBus> open_split_bus_or_say(const std::string& bus, const std::string& private_kiosk,
                                             const std::string& role, const std::string& who);

// The components' "end" controls (split.control) as the supervising process hears them, by component.
struct SplitEnds {
  std::mutex mutex;
  std::condition_variable changed;
  std::map<std::string, nlohmann::json> ends;
  Subscription subscription;
  void watch(Bus& bus);
  // The component's end detail, or an empty object when it has not ended (call with mutex held).
  nlohmann::json of(const std::string& component) const;
};

// `dubravka component render` on `url`: in a window (`window`, `fullscreen`), else into `video_out`.
std::vector<std::string> render_command(const std::string& exe, const std::string& url, const kiosk::ViewOptions& view,
                                        bool window, bool fullscreen, const std::string& video_out, bool live);

}  // namespace dubravka::app
