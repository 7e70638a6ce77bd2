// bench_responsiveness: how soon the agent answers. Each recorded session is replayed paced (in real
// time, as a live kiosk runs: perception and ASR on their own threads, the kiosk ticking every 20 ms),
// and for every end of a visitor's line (the session's ground truth: its `speech` situations) the time
// to the first audio sample of the agent's next line is measured, with where it went: the endpointer
// (speech end to voice activity's end), recognition (to the recognizer's result), the dialogue and the
// realizer (to the first sample). Median per session; target under 700 ms, goal 500 ms. A turn the
// recognizer says nothing of (taken for non-speech) has no answer and is only counted.
//
//   bench_responsiveness [--speed 1] [--csv FILE] [SESSION_DIR...]   (default: every built session)
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "dubravka/core/behaviour_messages.hpp"
#include "dubravka/core/clock.hpp"
#include "dubravka/core/local_bus.hpp"
#include "dubravka/core/message_types.hpp"
#include "dubravka/core/paths.hpp"
#include "dubravka/core/session.hpp"
#include "dubravka/core/session_reader.hpp"
#include "dubravka/core/speech_messages.hpp"
#include "dubravka/kiosk/kiosk.hpp"
#include "dubravka/kiosk/kiosk_inputs.hpp"

namespace fs = std::filesystem;
using namespace dubravka;

namespace {

double seconds(Duration d) { return std::chrono::duration<double>(d).count(); }

// What happened, in session seconds: t = the clock when the message was delivered (a paced replay's
// clock follows the wall), origin = its own time stamp.
struct Seen {
  std::string type, area, text;
  bool speaking = false;
  double t = 0, origin = 0;
};

struct Turn {
  std::string area;
  double end = 0;                     // the visitor's line ends (ground truth)
  std::optional<double> vad_end;      // voice activity ends on that area's microphone (its last speech frame)
  std::optional<double> vad_said;     // ... and the endpointer says so (after its silence hangover)
  std::optional<double> heard;        // the recognizer's result (recognized or not) is published
  std::optional<double> answer;       // the agent's next line: its first audio sample
  std::string said;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

std::vector<Seen> replay(const Session& session, double speed) {
  VirtualClock clock(session.start);
  SystemClock wall;
  LocalBus bus;
  const bool paced = speed > 0;
  kiosk::KioskInputOptions in;
  in.deterministic = !paced;  // paced: the live kiosk's threads and queues
  auto inputs = std::make_unique<kiosk::KioskInputs>(bus, clock, session.cameras, session.microphones, in);
  kiosk::KioskOptions ko;
  ko.script = project_dir() / "scripts/dubrovnik.aiml";
  ko.pose_fps = 0;  // nothing draws; the poses are not what is measured
  auto agent = std::make_unique<kiosk::Kiosk>(bus, clock, ko);

  std::mutex mutex;
  std::vector<Seen> seen;
  SubscribeOptions now;
  now.name = "responsiveness";
  now.delivery = Delivery::Inline;
  std::vector<Subscription> subs;
  auto at = [&](TimePoint t) { return seconds(t - session.start); };
  for (const char* type : {"input.speech.activity", "input.speech.recognized", "input.speech.unrecognized", "dialogue.utterance"})
    subs.push_back(bus.subscribe(type, [&, type](const Message& m) {
      Seen s;
      s.type = type;
      s.t = at(clock.now());
      s.origin = at(m.origin);
      if (const auto* a = m.get<SpeechActivity>()) s.area = a->area, s.speaking = a->speaking;
      if (const auto* r = m.get<SpeechRecognized>()) s.area = r->area;
      if (const auto* u = m.get<SpeechUnrecognized>()) s.area = u->area;
      if (const auto* u = m.get<Utterance>()) s.text = u->text;
      std::lock_guard lock(mutex);
      seen.push_back(std::move(s));
    }, now));

  std::atomic<bool> done{false};
  std::thread ticker;
  if (paced) {
    // As `dubravka run` live: the kiosk ticks every 20 ms of the wall.
    ticker = std::thread([&] {
      while (!done) {
        agent->tick();
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    });
  } else {
    agent->tick_on_frames();
  }
  ReplayOptions options;
  options.speed = speed;
  options.wall = &wall;
  replay_session(session, bus, clock, options);
  inputs->finish();
  done = true;
  if (ticker.joinable()) ticker.join();
  agent->tick();
  for (auto& s : subs) s.unsubscribe();
  bus.shutdown();
  std::lock_guard lock(mutex);
  std::stable_sort(seen.begin(), seen.end(), [](const Seen& a, const Seen& b) { return a.t < b.t; });
  return seen;
}

std::vector<Turn> turns_of(const Session& session, const std::vector<Seen>& seen) {
  std::vector<Turn> turns;
  std::vector<double> starts;
  for (const auto& s : session.expected->situations)
    if (s.what == "speech") {
      Turn t;
      t.area = s.attributes.value("area", "");
      // The line's own end (end_s, written by the session builder since kiosk8); the window's end is
      // only that of its start (at most 1.5 s after it), which put long lines' answers up to seconds late.
      t.end = s.attributes.value("end_s", seconds(s.to));
      turns.push_back(t);
      starts.push_back(seconds(s.from) + 0.2);  // the situation opens 0.2 s before the line
    }
  for (std::size_t i = 0; i < turns.size(); ++i) {
    Turn& t = turns[i];
    // Up to the next visitor line's start (another turn), at most 5 s.
    double until = t.end + 5.0;
    for (double s : starts)
      if (s > t.end + 0.05) until = std::min(until, s);
    for (const auto& s : seen) {
      if (s.type == "input.speech.activity" && !s.speaking && s.area == t.area && !t.vad_end && s.origin >= t.end - 1.0 &&
          s.origin <= until)
        t.vad_end = s.origin, t.vad_said = s.t;
      if ((s.type == "input.speech.recognized" || s.type == "input.speech.unrecognized") && s.area == t.area && !t.heard &&
          s.t >= t.end - 1.0 && s.t <= until)
        t.heard = s.t;
    }
    // A second pass: the dialogue's line can be seen before the result that caused it, at the same time
    // (the dialogue hears the result first, inline, and answers at once).
    for (const auto& s : seen) {
      // Her answer: the first line once the recognizer has spoken (a line before it, e.g. a timer's, is
      // not caused by the question); a line the recognizer never spoke of is no answer.
      if (s.type == "dialogue.utterance" && t.heard && !t.answer && s.origin > t.end && s.origin >= *t.heard - 1e-3 &&
          s.origin <= until + 5.0) {
        t.answer = s.origin;
        t.said = s.text.substr(0, 48);
      }
    }
  }
  return turns;
}

}  // namespace

int main(int argc, char** argv) {
  double speed = 1;
  std::string csv;
  bool events = false;
  std::vector<fs::path> dirs;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--speed" && i + 1 < argc) speed = std::stod(argv[++i]);
    else if (a == "--csv" && i + 1 < argc) csv = argv[++i];
    else if (a == "--events") events = true;
    else if (a == "-h" || a == "--help") {
      std::cout << "usage: bench_responsiveness [--speed 1] [--csv FILE] [--events] [SESSION_DIR...]\n";
      return 0;
    } else dirs.emplace_back(a);
  }
  if (dirs.empty()) {
    for (const auto& e : fs::directory_iterator(project_dir() / "tests/recorded_sessions"))
      if (fs::exists(e.path() / "scenario.json")) dirs.push_back(e.path());
    std::sort(dirs.begin(), dirs.end());
  }
  std::ofstream table;
  if (!csv.empty()) {
    table.open(csv);
    table << "session,area,end_s,vad_end_ms,vad_said_ms,heard_ms,answer_ms,said\n";
  }
  std::vector<double> all;
  std::printf("%-24s %5s %8s %10s %10s %8s %9s %8s\n", "session", "turns", "answered", "median ms", "max ms",
              "vad end", "vad said", "heard");
  for (const auto& dir : dirs) {
    Session session;
    try {
      session = load_session(dir, SessionLoadOptions{false});
    } catch (const std::exception& e) {
      std::cerr << dir.string() << ": " << e.what() << "\n";
      return 2;
    }
    if (!session.expected) continue;
    const auto seen = replay(session, speed);
    if (events)  // what the measure is made from: when seen (session clock), its origin, what
      for (const auto& e : seen)
        std::printf("  %8.2f %8.2f %-26s %-5s %s%s\n", e.t, e.origin, e.type.c_str(), e.area.c_str(), e.speaking ? "speaking " : "", e.text.substr(0, 60).c_str());
    const auto turns = turns_of(session, seen);
    std::vector<double> lat, vad, said, heard;
    for (const auto& t : turns) {
      const auto ms = [&](const std::optional<double>& x) { return x ? std::to_string(static_cast<int>(1000 * (*x - t.end))) : std::string(); };
      if (table.is_open())
        table << session.name << "," << t.area << "," << t.end << "," << ms(t.vad_end) << "," << ms(t.vad_said) << "," << ms(t.heard) << ","
              << ms(t.answer) << ",\"" << t.said << "\"\n";
      if (!t.answer) continue;
      lat.push_back(1000 * (*t.answer - t.end));
      if (t.vad_end) vad.push_back(1000 * (*t.vad_end - t.end));
      if (t.vad_said) said.push_back(1000 * (*t.vad_said - t.end));
      if (t.heard) heard.push_back(1000 * (*t.heard - t.end));
    }
    all.insert(all.end(), lat.begin(), lat.end());
    std::printf("%-24s %5zu %8zu %10.0f %10.0f %8.0f %9.0f %8.0f\n", session.name.c_str(), turns.size(), lat.size(),
                median(lat), lat.empty() ? 0.0 : *std::max_element(lat.begin(), lat.end()), median(vad), median(said),
                median(heard));
    std::fflush(stdout);
  }
  std::printf("all: %zu answered turns, median %.0f ms (speed %g)\n", all.size(), median(all), speed);
  return 0;
}
