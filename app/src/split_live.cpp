// A live kiosk's components as processes (`dubravka run --split` with cameras, docs/mqtt.md): the inputs
// open the cameras and microphones (or files standing in for them) and perceive and recognize beside
// them; the dialogue and the realizer run on the wall clock and tick themselves, as `run` does in one
// process. No lockstep: origin times are wall times, compared across machines by the clock probes.
#include <unistd.h>

#include <atomic>
#include <condition_variable>
#include <iostream>
#include <mutex>
#include <optional>
#include <set>

#include <spdlog/spdlog.h>

#include "dubravka/core/diagnostic.hpp"
#include "dubravka/core/paths.hpp"
#include "dubravka/core/speech_messages.hpp"
#include "dubravka/core/time.hpp"
#include "dubravka/kiosk/config.hpp"
#include "dubravka/kiosk/health.hpp"
#include "dubravka/kiosk/kiosk.hpp"
#include "dubravka/kiosk/kiosk_inputs.hpp"
#include "dubravka/kiosk/script_watch.hpp"
#include "live_devices.hpp"
#include "split_component.hpp"
#include "split_link.hpp"

namespace dubravka::app {

using mqtt::SplitControl;

namespace {

// What a live stage hears of the others: the inputs' run and start, and the end of the one before it.
struct Roster {
  std::mutex mutex;
  std::condition_variable changed;
  bool ended = false;
  std::optional<TimePoint> started;  // when the inputs' devices started
  std::string run;                   // the inputs' run (their hello)
  std::optional<mqtt::DialogueSnapshot> found;  // the dialogue's state saved on the broker
  bool built = false;
};

}  // namespace

int run_live_inputs(const ComponentOptions& o) {
  const std::string who = "dubravka component " + o.name;
  kiosk::KioskConfig config;
  if (!o.config.empty()) {
    try {
      config = kiosk::load_kiosk_config(o.config);
    } catch (const InputError& e) {
      std::cerr << who << ": the configuration cannot be used:\n";
      for (const auto& d : e.diagnostics()) std::cerr << d.to_string() << "\n";
      return 2;
    }
  } else if (std::string error; !devices_from_args({o.cameras, o.mics, o.areas}, config, error)) {
    std::cerr << who << ": " << error << "\n";
    return 2;
  }
  SystemClock clock;
  std::unique_ptr<SplitLink> link = connect_or_say(o.bus, o.name, clock, who);
  if (!link) return 2;
  std::unique_ptr<LiveDevices> devices;
  std::unique_ptr<kiosk::KioskInputs> inputs;
  try {
    devices = std::make_unique<LiveDevices>(config, *link, clock);
    kiosk::KioskInputOptions io;
    io.deterministic = false;
    io.recognizer_settings = config.recognizer_settings;  // the configuration's thresholds, as `run` takes them
    io.perception = o.name != "asr";
    io.asr = o.name != "perception";
    io.faces = !o.no_faces;
    inputs = std::make_unique<kiosk::KioskInputs>(*link, clock, devices->cameras(), devices->microphones(), io);
  } catch (const std::exception& e) {
    std::cerr << who << ": " << e.what() << "\n";
    return 2;
  }
  const TimePoint start = clock.now();
  const std::string run = std::to_string(::getpid()) + "-" + std::to_string(to_ns(start));
  const nlohmann::json hello = {{"live", true}, {"start_ns", to_ns(start)}, {"session", "live"}, {"run", run}, {"step", 0}};
  ReadyRoll roll;
  link->carry_agent_voice_in();
  std::vector<Subscription> subs;
  std::atomic<kiosk::HealthMonitor*> health_of_frames{nullptr};  // set once the monitor runs
  subs.push_back(link->on_control([&](const SplitControl& c) {
    if (c.what == "join") link->send_control("hello", hello);  // a component (re)started later
    if (c.what == "ready") roll.add(c.from);
    // The render component counts what it draws: the render rate in kiosk.health, as in `run`.
    if (c.what == "frames" && c.from == "render")
      if (kiosk::HealthMonitor* h = health_of_frames.load()) h->frames_drawn(c.detail.value("frames", std::int64_t{0}));
  }));
  // The cameras start once the dialogue and the realizer can answer: the first visitor is not missed.
  std::vector<std::string> needed = {"dialogue", "realizer"};
  needed.insert(needed.end(), o.await.begin(), o.await.end());
  if (!await_ready(roll, *link, needed, [&] { return hello; }, o.wait_s, g_component_stop, who)) return g_component_stop ? 0 : 1;
  link->start_probes();
  // The devices' health (kiosk.health, retained on the broker) from where they are: frames and audio
  // never leave this process. The realizer's poses cross, so a stopped pose stream is named here too.
  kiosk::HealthOptions health_options;
  health_options.interval = from_seconds(o.health_interval_s > 0 ? o.health_interval_s : config.health_interval_s);
  for (const auto& c : devices->cameras()) health_options.cameras.push_back(c.id);
  for (const auto& m : devices->microphones()) health_options.microphones.push_back(m.id);
  kiosk::HealthMonitor health(*link, clock, health_options);
  health_of_frames = &health;
  health.start();
  devices->start();
  link->send_control("started", {{"start_ns", to_ns(clock.now())}});  // the transcript's times count from here
  std::cerr << who << ": live with " << devices->cameras().size() << " camera(s) and " << devices->microphones().size()
            << " microphone(s)";
  for (std::size_t i = 0; i < config.recognizer_settings.size(); ++i)
    std::cerr << (i ? ", " : "; recognizer: ") << config.recognizer_settings[i];
  std::cerr << "\n";
  while (!g_component_stop && (o.seconds <= 0 || clock.now() - start < from_seconds(o.seconds))) {
    health.heartbeat();
    clock.sleep_until(std::min(clock.now() + std::chrono::milliseconds(100), start + from_seconds(o.seconds > 0 ? o.seconds : 1e9)));
  }
  devices->stop();
  health_of_frames = nullptr;
  health.stop();
  inputs->finish();
  const kiosk::KioskInputStats in = inputs->stats();
  link->send_control("end", {{"played_ns", (clock.now() - start).count()},
                             {"perceived", in.frames},
                             {"utterances", in.utterances},
                             {"recognized", in.recognized},
                             {"unrecognized", in.unrecognized},
                             {"collisions", in.collisions},
                             {"clock", mqtt::ClockSkew{o.name, link->skew()}}});
  link->close(subs, std::cerr, who);
  std::cerr << who << ": " << in.frames << " frames perceived, " << in.utterances << " utterance(s), " << in.recognized
            << " recognized\n";
  return 0;
}

int run_live_stage(const ComponentOptions& o) {
  const std::string who = "dubravka component " + o.name;
  const bool is_dialogue = o.name == "dialogue";
  SystemClock clock;
  std::unique_ptr<SplitLink> link = connect_or_say(o.bus, o.name, clock, who);
  if (!link) return 2;
  link->follow(is_dialogue ? std::set<std::string>{"inputs", "perception", "asr"} : std::set<std::string>{"dialogue"});
  Roster roster;
  std::vector<Subscription> subs;
  subs.push_back(link->on_control([&](const SplitControl& c) {
    std::unique_lock lock(roster.mutex);
    if (c.what == "hello" && is_source_role(c.from)) {
      roster.run = c.detail.value("run", std::string());
      roster.changed.notify_all();
      const bool built = roster.built;
      lock.unlock();
      if (built) link->send_control("ready", {{"live", true}});
      return;
    }
    if (c.what == "started" && is_source_role(c.from)) roster.started = from_ns(c.detail.value("start_ns", std::int64_t{0}));
    if (c.what == "end" && (is_dialogue ? is_source_role(c.from) : c.from == "dialogue")) roster.ended = true;
  }));
  kiosk::KioskOptions ko = stage_options(o, is_dialogue);
  if (is_dialogue) {
    // Restarted mid-run, the dialogue goes on from the state it saved (retained dialogue.state) rather
    // than greeting the visitors again; the inputs' hello names the run it must come from.
    SubscribeOptions now;
    now.delivery = Delivery::Inline;
    now.name = "split saved dialogue";
    subs.push_back(link->subscribe(std::string(mqtt::DialogueSnapshot::kType), [&](const Message& m) {
      std::lock_guard lock(roster.mutex);
      if (const auto* d = m.get<mqtt::DialogueSnapshot>(); d && !roster.built) roster.found = *d;
    }, now));
    link->mqtt().take_retained();
    // Ended cleanly, it leaves no state behind for a later run to find (killed, it does: its restart resumes).
    link->mqtt().clear_retained_at_shutdown(std::string(mqtt::DialogueSnapshot::kType));
    link->send_control("join");
    std::unique_lock lock(roster.mutex);
    roster.changed.wait_for(lock, std::chrono::milliseconds(1500), [&] { return !roster.run.empty(); });
    if (roster.found && !roster.run.empty() && roster.found->run == roster.run) {
      ko.resume_dialogue = roster.found->state.dump();
      std::cerr << who << ": resuming from the dialogue state saved in this run\n";
    } else if (roster.found) {
      std::cerr << who << ": the dialogue state on the broker is from another run (" << roster.found->run << "): not used\n";
    }
  }
  ko.play_audio = !is_dialogue && !o.no_audio;
  ko.audio_device = o.audio_device;
  ko.keep_lines = 100;
  std::unique_ptr<kiosk::Kiosk> kiosk;
  kiosk = build_stage_or_say(*link, clock, ko, who);
  if (!kiosk) return 2;
  if (!is_dialogue) link->carry_agent_voice_out();
  {
    std::lock_guard lock(roster.mutex);
    roster.built = true;
  }
  link->send_control("ready", {{"live", true}});
  link->start_probes();
  const TimePoint built = clock.now();
  // The author saves the script: checked, and taken at the next idle moment or refused (as in `run`).
  std::optional<kiosk::ScriptWatcher> script_watch;
  if (is_dialogue) script_watch.emplace(*kiosk, *link, clock, ko.script);
  std::size_t printed = 0;
  std::string saved = ko.resume_dialogue;
  TimePoint next_save = built;
  auto ended = [&] {
    std::lock_guard lock(roster.mutex);
    return roster.ended;
  };
  while (!g_component_stop && !ended()) {
    if (script_watch) script_watch->poll();
    kiosk->tick();
    // The transcript as `run` prints it (the supervisor's terminal shows it).
    if (is_dialogue && kiosk->spoken_count() > printed) {
      TimePoint start = built;
      {
        std::lock_guard lock(roster.mutex);
        if (roster.started) start = *roster.started;
      }
      for (const auto& line : kiosk->spoken_from(printed, &printed))
        std::cout << "[" << to_seconds(line.time - start) << " s] to " << line.utterance.addressee << ": " << line.utterance.text << std::endl;
    }
    if (is_dialogue && clock.now() >= next_save) {  // the state when it has changed, ten times a second at most
      next_save = clock.now() + std::chrono::milliseconds(100);
      std::string state = kiosk->dialogue_snapshot();
      std::string run;
      {
        std::lock_guard lock(roster.mutex);
        run = roster.run;
      }
      if (state != saved && !run.empty()) {
        saved = std::move(state);
        link->publish(make_message(mqtt::DialogueSnapshot{run, 0, 0, nlohmann::json::parse(saved)}, o.name, clock.now(), clock));
      }
    }
    clock.sleep_until(clock.now() + std::chrono::milliseconds(20));
  }
  link->send_control("end", stage_end_detail(*kiosk, is_dialogue, *link));
  link->close(subs, std::cerr, who);
  say_stage_done(*kiosk, is_dialogue, who);
  return 0;
}

}  // namespace dubravka::app
