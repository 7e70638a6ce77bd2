// Soak (issue 19): recorded sessions replayed in a loop through the whole pipeline (perception, ASR,
// dialogue, realizer with espeak-ng speech, pose stream), as fast as it runs, for --minutes. After
// every loop: resident memory, open file descriptors, threads, and the answer latency (from the end
// of a visitor's speech to the agent's next line) per session. The targets: memory growth under 5 MB
// after the first loop, no growth in answer latency, no descriptor or thread leaked. Resident memory is
// read after each loop's kiosk has ended (it gives its freed heap back: Kiosk, KioskInputs); the peak
// while a kiosk runs (VmHWM), RSS by kind and the heap in use are printed beside it.
//   bench_soak [--minutes 60 | --loops N] [--session DIR]... [--smaps DIR]
#include <dirent.h>
#include <malloc.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <map>
#include <mutex>

#include <CLI/CLI.hpp>

#include "dubravka/core/local_bus.hpp"
#include "dubravka/core/message_types.hpp"
#include "dubravka/core/session_reader.hpp"
#include "dubravka/core/speech_messages.hpp"
#include "dubravka/kiosk/health.hpp"
#include "dubravka/kiosk/kiosk.hpp"
#include "dubravka/kiosk/kiosk_inputs.hpp"

using namespace dubravka;

namespace {

int count_entries(const char* dir) {
  int n = 0;
  if (DIR* d = ::opendir(dir)) {
    while (const dirent* e = ::readdir(d)) n += e->d_name[0] != '.';
    ::closedir(d);
  }
  return n - (std::string(dir) == "/proc/self/fd" ? 1 : 0);  // opendir's own descriptor
}

// Bytes the program holds on the heap (glibc's count), in MB: what the resident size contains besides
// the allocator's free pages, so a growing RSS can be told from a growing heap.
double heap_in_use_mb() {
  const struct mallinfo2 m = ::mallinfo2();
  return static_cast<double>(m.uordblks + m.hblkhd) / (1024.0 * 1024.0);
}

// Resident memory by kind (/proc/self/status): anonymous (the heap, stacks, anonymous mappings) and
// file-backed (mapped model and library files: pages the kernel may drop and read again).
struct Resident {
  double anon = 0, file = 0, peak = 0;  // peak: VmHWM, the most the process has had resident
};
Resident resident_by_kind() {
  std::ifstream status("/proc/self/status");
  Resident r;
  for (std::string line; std::getline(status, line);) {
    std::istringstream in(line);
    std::string key;
    double kb = 0;
    in >> key >> kb;
    if (key == "RssAnon:") r.anon = kb / 1024;
    if (key == "RssFile:") r.file = kb / 1024;
    if (key == "VmHWM:") r.peak = kb / 1024;
  }
  return r;
}

struct LoopResult {
  double latency_s = 0;  // mean over the turns
  int turns = 0;
  int lines = 0;
  int visits_ended = 0;         // the kiosk's own: the last visitor gone and her silent
  double released_mb = 0;       // what it gave back to the system then (release_free_memory)
};

// One replay of `session` through the kiosk's stages, as `dubravka replay` does.
LoopResult replay_once(const Session& session, const std::filesystem::path& script) {
  VirtualClock clock(session.start);
  LocalBus bus;
  kiosk::KioskInputs inputs(bus, clock, session.cameras, session.microphones);
  kiosk::KioskOptions options;
  options.script = script;
  kiosk::Kiosk kiosk(bus, clock, options);
  kiosk.tick_on_frames();
  std::mutex mutex;
  std::vector<TimePoint> speech_ends, lines;
  SubscribeOptions o;
  o.delivery = Delivery::Inline;
  auto a = bus.subscribe(std::string(types::kSpeechActivity), [&](const Message& m) {
    if (const auto* s = m.get<SpeechActivity>(); s && !s->speaking) {
      std::lock_guard lock(mutex);
      speech_ends.push_back(m.origin);
    }
  }, o);
  auto u = bus.subscribe(std::string(types::kUtterance), [&](const Message& m) {
    std::lock_guard lock(mutex);
    lines.push_back(m.origin);
  }, o);
  replay_session(session, bus, clock);
  inputs.finish();
  kiosk.tick();
  bus.shutdown();
  LoopResult r;
  r.visits_ended = kiosk.visits_ended();
  r.released_mb = kiosk.memory_released_mb();
  // Each end of speech answered by the next line (several ends before one line: one turn, from the last).
  r.lines = static_cast<int>(lines.size());
  double sum = 0;
  std::size_t li = 0;
  for (std::size_t i = 0; i < speech_ends.size(); ++i) {
    while (li < lines.size() && lines[li] < speech_ends[i]) ++li;
    if (li == lines.size()) break;
    if (i + 1 < speech_ends.size() && speech_ends[i + 1] < lines[li]) continue;
    const double l = to_seconds(lines[li] - speech_ends[i]);
    if (l > 10) continue;  // not an answer: the next line came from a timer long after
    sum += l;
    ++r.turns;
  }
  r.latency_s = r.turns > 0 ? sum / r.turns : 0;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Soak: recorded sessions through the whole pipeline in a loop");
  double minutes = 60;
  std::vector<std::string> sessions;
  int max_loops = 0;
  std::string smaps_dir;
  app.add_option("--minutes", minutes, "How long to run (whole loops)")->capture_default_str();
  app.add_option("--loops", max_loops, "Stop after this many loops (0: --minutes decides)");
  app.add_option("--session", sessions, "Sessions to loop over (default: welcome_second_visitor and the held-out interruption)");
  app.add_option("--smaps", smaps_dir, "Copy /proc/self/smaps into this folder after every loop (smaps.N): where a step in memory is");
  CLI11_PARSE(app, argc, argv);
  const std::filesystem::path tests = DUBRAVKA_TEST_DATA;
  if (sessions.empty())
    sessions = {(tests / "recorded_sessions/welcome_second_visitor").string(), (tests / "recorded_sessions/interruption").string()};
  std::vector<Session> loaded;
  for (const auto& s : sessions) loaded.push_back(load_session(s));
  const auto script = tests / "../scripts/dubrovnik.aiml";
  const auto t0 = std::chrono::steady_clock::now();
  double rss_first = 0, rss_max_after_first = 0, peak_first = 0, peak_last = 0;
  int fds_first = 0, threads_first = 0, fds_last = 0, threads_last = 0;
  std::map<std::string, std::vector<double>> latency;
  std::cout << "loop  minutes  rss_mb  anon_mb  file_mb  peak_mb  heap_mb  fds  threads  latency_s per session\n";
  int loop = 0;
  while (loop == 0 || (max_loops > 0 ? loop < max_loops : std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < minutes * 60)) {
    std::string lat;
    for (const auto& s : loaded) {
      const LoopResult r = replay_once(s, script);
      latency[s.name].push_back(r.latency_s);
      lat += " " + s.name + "=" + std::to_string(r.latency_s).substr(0, 5) + " (" + std::to_string(r.turns) + " turns, " + std::to_string(r.lines) + " lines, " + std::to_string(r.visits_ended) + " visit(s) ended, " +
             std::to_string(r.released_mb).substr(0, 5) + " MB released)";
    }
    const double rss = kiosk::resident_mb();
    const Resident kinds = resident_by_kind();
    if (!smaps_dir.empty()) {
      std::filesystem::create_directories(smaps_dir);
      std::ifstream in("/proc/self/smaps");  // a /proc file has no size: copied by reading
      std::ofstream(std::filesystem::path(smaps_dir) / ("smaps." + std::to_string(loop))) << in.rdbuf();
    }
    fds_last = count_entries("/proc/self/fd");
    threads_last = count_entries("/proc/self/task");
    peak_last = kinds.peak;
    if (loop == 0) {
      peak_first = kinds.peak;
      rss_first = rss;
      fds_first = fds_last;
      threads_first = threads_last;
    } else {
      rss_max_after_first = std::max(rss_max_after_first, rss);
    }
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / 60;
    std::cout << loop << "  " << elapsed << "  " << rss << "  " << kinds.anon << "  " << kinds.file << "  " << kinds.peak << "  " << heap_in_use_mb() << "  " << fds_last << "  " << threads_last << " " << lat << std::endl;
    ++loop;
  }
  const double growth = loop > 1 ? rss_max_after_first - rss_first : 0;
  std::cout << "\nloops: " << loop << "; resident memory after the first loop " << rss_first << " MB, growth after it at most "
            << growth << " MB (target < 5)\n";
  // Not judged (the target is what stays resident), shown: the most resident while a kiosk ran.
  std::cout << "peak resident memory (VmHWM) " << peak_first << " MB after the first loop, " << peak_last << " MB at the end\n";
  std::cout << "file descriptors " << fds_first << " -> " << fds_last << ", threads " << threads_first << " -> " << threads_last << "\n";
  bool latency_ok = true;
  for (const auto& [name, v] : latency) {
    std::cout << "answer latency " << name << ": first loop " << v.front() << " s, last loop " << v.back() << " s\n";
    latency_ok = latency_ok && v.back() <= v.front() + 0.05;
  }
  const bool ok = growth < 5 && fds_last <= fds_first && threads_last <= threads_first && latency_ok;
  std::cout << (ok ? "soak: all targets met\n" : "soak: a target was missed\n");
  return ok ? 0 : 1;
}
