// Measuring word onsets from one and the same espeak-ng state. espeak-ng 1.51 carries synthesis state
// from one text to the next within a process (wavegen's pitch flutter index and wave phase, the C
// library's rand() for noise), so a text said after other texts came out with onsets moved by up to
// tens of ms: the training targets and the evaluation's truth depended on the corpus's order. Every
// text is therefore said by a child forked from a helper process that initialised espeak-ng and never
// synthesizes; the helper is itself forked once, on first use, and ends with this process.
#include <fcntl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <stdexcept>

#include "dubravka/core/espeak_engine.hpp"
#include "dubravka/realizer/speech/word_timing.hpp"

namespace dubravka::realizer::speech {
namespace {

// Frames on the wire: little helpers that put and take plain values and length-prefixed strings.
struct Bytes {
  std::string data;
  std::size_t at = 0;
  bool ok = true;
  template <class T>
  void put(const T& v) { data.append(reinterpret_cast<const char*>(&v), sizeof v); }
  void put_string(const std::string& s) { put(static_cast<std::uint64_t>(s.size())), data += s; }
  template <class T>
  T take() {
    T v{};
    if (at + sizeof v > data.size()) { ok = false; return v; }
    std::memcpy(&v, data.data() + at, sizeof v);
    at += sizeof v;
    return v;
  }
  std::string take_string() {
    const auto n = take<std::uint64_t>();
    if (!ok || at + n > data.size()) { ok = false; return {}; }
    std::string s = data.substr(at, n);
    at += n;
    return s;
  }
};

// `socket`: send() without SIGPIPE (the other side may have ended); else a plain write (the grandchild's pipe).
bool write_all(int fd, const char* p, std::size_t n, bool socket = true) {
  while (n > 0) {
    const ssize_t w = socket ? ::send(fd, p, n, MSG_NOSIGNAL) : ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w, n -= static_cast<std::size_t>(w);
  }
  return true;
}

bool read_all(int fd, char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t r = ::read(fd, p, n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    p += r, n -= static_cast<std::size_t>(r);
  }
  return true;
}

// One frame: its length, then its bytes.
bool send_frame(int fd, const std::string& payload) {
  const auto n = static_cast<std::uint64_t>(payload.size());
  return write_all(fd, reinterpret_cast<const char*>(&n), sizeof n) && write_all(fd, payload.data(), payload.size());
}

bool receive_frame(int fd, std::string* payload) {
  std::uint64_t n = 0;
  if (!read_all(fd, reinterpret_cast<char*>(&n), sizeof n) || n > (std::uint64_t{1} << 32)) return false;
  payload->assign(n, '\0');
  return read_all(fd, payload->data(), n);
}

// In the grandchild: say it, send the words and their starts back through `fd`, and end.
[[noreturn]] void say_and_exit(int fd, const std::string& text, const Voice& voice) {
  const Utterance u = measure_here(text, voice);
  Bytes b;
  b.put(u.end);
  b.put(static_cast<std::uint64_t>(u.words.size()));
  for (std::size_t i = 0; i < u.words.size(); ++i) b.put_string(u.words[i]), b.put(u.starts[i]);
  _exit(write_all(fd, b.data.data(), b.data.size(), false) ? 0 : 1);
}

// The helper's loop: one request (voice, text) at a time, each said by a fresh fork of this state.
[[noreturn]] void serve(int fd) {
  Tts::instance();  // espeak-ng initialised here, once, so that no grandchild pays for it
  std::string request;
  while (receive_frame(fd, &request)) {
    Bytes in{request};
    Voice v;
    v.name = in.take_string();
    v.rate = in.take<int>(), v.pitch = in.take<int>(), v.volume = in.take<int>(), v.range = in.take<int>();
    const std::string text = in.take_string();
    std::string answer;  // empty: failed
    int p[2];
    if (in.ok && ::pipe(p) == 0) {
      const pid_t child = ::fork();
      if (child == 0) {
        ::close(p[0]);
        say_and_exit(p[1], text, v);
      }
      ::close(p[1]);
      char buffer[65536];
      for (ssize_t r; child > 0 && (r = ::read(p[0], buffer, sizeof buffer)) != 0;) {
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) break;
        answer.append(buffer, static_cast<std::size_t>(r));
      }
      ::close(p[0]);
      int status = 0;
      while (child > 0 && ::waitpid(child, &status, 0) < 0 && errno == EINTR) {
      }
      if (child <= 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) answer.clear();
    }
    if (!send_frame(fd, answer)) break;
  }
  _exit(0);
}

class MeasuringHelper {
 public:
  static MeasuringHelper& instance() {
    static MeasuringHelper helper;
    return helper;
  }

  Utterance measure(const std::string& text, const Voice& voice) {
    std::lock_guard lock(mutex_);
    if (fd_ < 0) throw std::runtime_error("cannot measure word onsets: " + error_);
    Bytes out;
    out.put_string(voice.name);
    out.put(voice.rate), out.put(voice.pitch), out.put(voice.volume), out.put(voice.range);
    out.put_string(text);
    Bytes in;
    if (!send_frame(fd_, out.data) || !receive_frame(fd_, &in.data))
      throw std::runtime_error("cannot measure word onsets: the measuring process ended (" + std::string(std::strerror(errno)) + ")");
    Utterance u;
    if (in.data.empty()) return u;  // the grandchild failed: nothing measured (the caller drops it)
    u.end = in.take<double>();
    const auto n = in.take<std::uint64_t>();
    for (std::uint64_t i = 0; in.ok && i < n; ++i) {
      u.words.push_back(in.take_string());
      u.starts.push_back(in.take<double>());
    }
    if (!in.ok) throw std::runtime_error("cannot measure word onsets: a malformed answer from the measuring process");
    return u;
  }

 private:
  MeasuringHelper() {
    int sv[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) {
      error_ = std::string("socketpair: ") + std::strerror(errno);
      return;
    }
    std::fflush(nullptr);  // nothing buffered is written twice
    // No other thread may be inside espeak-ng while the engine's memory is copied.
    core::EspeakEngine& engine = core::espeak_engine();
    engine.mutex.lock();
    pid_ = ::fork();
    if (pid_ == 0) {
      engine.mutex.unlock();  // the copy's lock: no thread of this process holds it
      // No PR_SET_PDEATHSIG (it follows the forking thread, not the process): the helper ends when
      // this socket's other end closes, which the kernel does when the process ends, however it ends.
      ::close(sv[0]);
      serve(sv[1]);
    }
    engine.mutex.unlock();
    ::close(sv[1]);
    if (pid_ < 0) {
      error_ = std::string("fork: ") + std::strerror(errno);
      ::close(sv[0]);
      return;
    }
    fd_ = sv[0];
  }
  ~MeasuringHelper() {
    if (fd_ >= 0) ::close(fd_);  // the helper reads the end and exits
    if (pid_ > 0)
      while (::waitpid(pid_, nullptr, 0) < 0 && errno == EINTR) {
      }
  }

  std::mutex mutex_;
  pid_t pid_ = -1;
  int fd_ = -1;
  std::string error_;
};

}  // namespace

Utterance measure(const std::string& sentence, const Voice& voice) { return MeasuringHelper::instance().measure(sentence, voice); }

void start_measuring() { MeasuringHelper::instance(); }

Utterance measure_here(const std::string& sentence, const Voice& voice) {
  Synthesis s = Tts::instance().say(sentence, voice);
  Utterance u;
  for (const SynthWord& w : s.words) {
    u.words.push_back(w.text);
    u.starts.push_back(w.start);
  }
  u.end = s.duration();
  return u;
}

}  // namespace dubravka::realizer::speech
