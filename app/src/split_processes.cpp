#include "split_processes.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <spdlog/spdlog.h>

namespace dubravka::app {

namespace {

sockaddr_in loopback(int port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  return a;
}

int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a = loopback(0);
  socklen_t len = sizeof a;
  const bool ok = fd >= 0 && ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
                  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0;
  if (fd >= 0) ::close(fd);
  if (!ok) throw std::runtime_error("no free port on 127.0.0.1 for the private broker");
  return ntohs(a.sin_port);
}

bool accepts(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a = loopback(port);
  const bool ok = fd >= 0 && ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  if (fd >= 0) ::close(fd);
  return ok;
}

std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

PrivateBroker::PrivateBroker() {
  std::string templ = (std::filesystem::temp_directory_path() / "dubravka-broker-XXXXXX").string();
  if (!::mkdtemp(templ.data())) throw std::runtime_error("cannot make a folder for the private broker");
  dir_ = templ;
  port_ = free_port();
  {
    std::ofstream conf(dir_ / "mosquitto.conf");
    conf << "listener " << port_ << " 127.0.0.1\nallow_anonymous true\nset_tcp_nodelay true\npersistence false\n"
         << "max_queued_messages 100000\n";
    if (::geteuid() == 0) conf << "user root\n";  // mosquitto would become `mosquitto`, who cannot read this folder
  }
  const std::string conf = (dir_ / "mosquitto.conf").string(), log = (dir_ / "mosquitto.log").string();
  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error("fork failed for the private broker");
  if (pid_ == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0600);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    ::execlp("mosquitto", "mosquitto", "-c", conf.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  for (int i = 0; i < 500; ++i) {
    if (accepts(port_)) return;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      throw std::runtime_error("mosquitto exited at start (is the Debian package mosquitto installed?):\n" + read_all(log));
    }
    ::usleep(10000);
  }
  throw std::runtime_error("mosquitto does not listen on 127.0.0.1:" + std::to_string(port_) + ":\n" + read_all(log));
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

}  // namespace dubravka::app
