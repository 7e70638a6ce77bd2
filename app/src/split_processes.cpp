#include "split_processes.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "dubravka/core/mosquitto.hpp"
#include "dubravka/mqtt/split_messages.hpp"

namespace dubravka::app {

PrivateBroker::PrivateBroker() {
  std::string templ = (std::filesystem::temp_directory_path() / "dubravka-broker-XXXXXX").string();
  if (!::mkdtemp(templ.data())) throw std::runtime_error("cannot make a folder for the private broker");
  dir_ = templ;
  port_ = core::free_loopback_port();
  if (port_ == 0) throw std::runtime_error("no free port on 127.0.0.1 for the private broker");
  {
    std::ofstream conf(dir_ / "mosquitto.conf");
    conf << "listener " << port_ << " 127.0.0.1\nallow_anonymous true\nset_tcp_nodelay true\npersistence false\n"
         << "max_queued_messages 100000\n";
    if (::geteuid() == 0) conf << "user root\n";  // mosquitto would become `mosquitto`, who cannot read this folder
  }
  pid_ = core::start_mosquitto(dir_ / "mosquitto.conf", dir_ / "mosquitto.log", port_);
}

PrivateBroker::~PrivateBroker() {
  if (pid_ > 0) {
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

std::string self_executable() {
  std::error_code ec;
  auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("dubravka") : p.string();
}

Supervisor::~Supervisor() { stop(); }

void Supervisor::launch(Child& c) {
  std::vector<char*> argv;
  for (auto& a : c.argv) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    spdlog::error("split: cannot start {}: fork failed", c.name);
    return;
  }
  if (pid == 0) {
    ::dup2(2, 1);  // the children's reports go to standard error: the parent's output stays its own
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  c.pid = pid;
}

void Supervisor::start(std::string name, std::vector<std::string> argv) {
  std::lock_guard lock(mutex_);
  Child c;
  c.name = std::move(name);
  c.argv = std::move(argv);
  launch(c);
  children_.push_back(std::move(c));
  if (!watcher_.joinable()) watcher_ = std::thread([this] { watch(); });
}

void Supervisor::watch() {
  while (!stopping_) {
    {
      std::lock_guard lock(mutex_);
      const auto now = std::chrono::steady_clock::now();
      for (Child& c : children_) {
        if (c.pid > 0) {
          int status = 0;
          if (::waitpid(c.pid, &status, WNOHANG) != c.pid) continue;
          c.pid = -1;
          if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
            c.finished = true;
            continue;
          }
          const std::string how = WIFSIGNALED(status) ? "killed by signal " + std::to_string(WTERMSIG(status))
                                                      : "exited with status " + std::to_string(WEXITSTATUS(status));
          if (stopping_) continue;
          if (c.restarts >= max_restarts) {
            spdlog::error("split: component {} {}; given up after {} restarts", c.name, how, c.restarts);
            given_up_ = c.name;
            continue;
          }
          spdlog::warn("split: component {} {}; restarting in {} ms", c.name, how, c.backoff.count());
          c.restart_at = now + c.backoff;
          c.backoff = std::min(c.backoff * 2, std::chrono::milliseconds(8000));
        } else if (!c.finished && c.restart_at != std::chrono::steady_clock::time_point{} && now >= c.restart_at) {
          c.restart_at = {};
          ++c.restarts;
          launch(c);
          spdlog::info("split: component {} started again (restart {}, pid {})", c.name, c.restarts, c.pid);
        }
      }
    }
    ::usleep(20000);
  }
}

void Supervisor::stop(std::chrono::milliseconds grace) {
  if (stopping_.exchange(true)) return;
  if (watcher_.joinable()) watcher_.join();
  std::lock_guard lock(mutex_);
  for (Child& c : children_)
    if (c.pid > 0) ::kill(c.pid, SIGTERM);
  const auto until = std::chrono::steady_clock::now() + grace;
  for (Child& c : children_) {
    while (c.pid > 0) {
      int status = 0;
      if (::waitpid(c.pid, &status, WNOHANG) == c.pid) {
        c.pid = -1;
        break;
      }
      if (std::chrono::steady_clock::now() > until) {
        spdlog::warn("split: component {} did not stop within {} ms: killed", c.name, grace.count());
        ::kill(c.pid, SIGKILL);
        ::waitpid(c.pid, &status, 0);
        c.pid = -1;
        break;
      }
      ::usleep(20000);
    }
  }
}

pid_t Supervisor::pid(const std::string& name) const {
  std::lock_guard lock(mutex_);
  for (const Child& c : children_)
    if (c.name == name) return c.pid;
  return -1;
}

int Supervisor::restarts(const std::string& name) const {
  std::lock_guard lock(mutex_);
  for (const Child& c : children_)
    if (c.name == name) return c.restarts;
  return 0;
}

bool Supervisor::all_finished() const {
  std::lock_guard lock(mutex_);
  for (const Child& c : children_)
    if (!c.finished) return false;
  return true;
}

std::string Supervisor::given_up() const {
  std::lock_guard lock(mutex_);
  return given_up_;
}

std::string plain_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

SplitBus open_split_bus(const std::string& bus, const std::string& private_kiosk, const std::string& role) {
  SplitBus out;
  out.url = bus;
  if (out.url.empty() || out.url == "local") {
    out.broker = std::make_unique<PrivateBroker>();
    out.url = "mqtt://127.0.0.1:" + std::to_string(out.broker->port()) + "/" + private_kiosk;
  }
  mqtt::MqttBusOptions options = mqtt::parse_bus_url(out.url);
  options.resume_retained = false;
  options.queue_capacity = 1 << 16;
  options.client_id = "dubravka-" + options.kiosk + "-" + role;
  out.bus = std::make_unique<mqtt::MqttBus>(std::move(options), mqtt::split_registry());
  return out;
}

std::optional<SplitBus> open_split_bus_or_say(const std::string& bus, const std::string& private_kiosk,
                                             const std::string& role, const std::string& who) {
  try {
    return open_split_bus(bus, private_kiosk, role);
  } catch (const std::exception& e) {
    std::cerr << who << ": " << e.what() << "\n";
    return std::nullopt;
  }
}

void SplitEnds::watch(Bus& bus) {
  SubscribeOptions now;
  now.delivery = Delivery::Inline;
  now.name = "split ends";
  subscription = bus.subscribe(std::string(mqtt::SplitControl::kType), [this](const Message& m) {
    const auto* c = m.get<mqtt::SplitControl>();
    if (!c || c->what != "end") return;
    std::lock_guard lock(mutex);
    ends[c->from] = c->detail;
    changed.notify_all();
  }, now);
}

nlohmann::json SplitEnds::of(const std::string& component) const {
  const auto it = ends.find(component);
  return it == ends.end() ? nlohmann::json::object() : it->second;
}

std::vector<std::string> render_command(const std::string& exe, const std::string& url, const kiosk::ViewOptions& view,
                                        bool window, bool fullscreen, const std::string& video_out, bool live) {
  std::vector<std::string> argv = {exe, "component", "render", "--bus", url};
  if (live) argv.push_back("--live");
  argv.insert(argv.end(), {"--size", view.size, "--fps", plain_number(view.fps), "--quality", view.quality, "--framing", view.framing});
  if (window) {
    argv.push_back("--window");
    if (fullscreen) argv.push_back("--fullscreen");
  } else {
    argv.insert(argv.end(), {"--out", video_out});
  }
  return argv;
}

}  // namespace dubravka::app
