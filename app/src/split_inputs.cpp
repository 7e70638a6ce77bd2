// `dubravka component inputs|perception|asr --session DIR`: the cameras and microphones of a recorded
// session read by the process that perceives and recognizes them; it holds the session clock and, with
// --lockstep, waits for the dialogue to settle each step (split_messages.hpp), so a replay through
// separate processes decides what one process decides.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <iostream>
#include <mutex>
#include <set>

#include <spdlog/spdlog.h>

#include "dubravka/core/message_types.hpp"
#include "dubravka/core/session_reader.hpp"
#include "dubravka/core/speech_messages.hpp"
#include "dubravka/core/time.hpp"
#include "dubravka/kiosk/kiosk_inputs.hpp"
#include "split_component.hpp"
#include "replay.hpp"
#include "split_link.hpp"

namespace dubravka::app {

using mqtt::SplitControl;
using mqtt::SplitStep;

bool is_source_role(const std::string& role) { return role == "inputs" || role == "perception" || role == "asr"; }

namespace {

constexpr std::chrono::seconds kAskAgain{2};

// What the session reader publishes goes here: after each frame, and after each audio block that made
// the inputs say something, one lockstep step.
class SteppingBus final : public Bus {
 public:
  SteppingBus(SplitLink& link, bool lockstep, double wait_s) : link_(link), lockstep_(lockstep), wait_s_(wait_s) {
    SubscribeOptions now;
    now.name = "split settled";
    now.delivery = Delivery::Inline;
    sub_ = link_.subscribe(std::string(SplitStep::kType), [this](const Message& m) {
      const auto* s = m.get<SplitStep>();
      if (!s || !s->settled || s->from != "dialogue") return;
      std::lock_guard lock(mutex_);
      settled_ = std::max(settled_, s->n);
      changed_.notify_all();
    }, now);
  }
  ~SteppingBus() override { sub_.unsubscribe(); }
  // A dialogue restarted mid-session never saw the step in progress: it gets it again.
  void resend() {
    std::unique_lock lock(mutex_);
    if (n_ == 0 || settled_ >= n_) return;
    const SplitStep again = last_;
    lock.unlock();
    spdlog::warn("split: the dialogue is back: step {} sent again", again.n);
    link_.send_step(again);
  }
  std::uint64_t step_now() const { return n_; }

  bool publish(Message message) override {
    const bool frame = message.type == types::kCameraFrame;
    const bool audio = message.type == types::kAudioBlock;
    const bool ok = link_.publish(std::move(message));
    if (lockstep_ && (frame || audio)) {
      const bool said = link_.take_sent() > 0;
      if (frame || said) step(frame);
    }
    return ok;
  }
  // One step and its settling (the end of input: as the one-process replay's last tick).
  void step(bool frame) {
    SplitStep s;
    s.frame = frame;
    {
      std::lock_guard lock(mutex_);
      s.n = ++n_;
      last_ = s;
    }
    link_.send_step(s);
    std::unique_lock lock(mutex_);
    // A step or its answer lost (a broker that went away and came back): asked again every 2 s; the
    // others answer a step they have done without doing it again (split_stages.cpp).
    auto done = [&] { return settled_ >= n_ || g_component_stop; };
    const int asks = std::max(1, static_cast<int>(std::ceil(wait_s_ / static_cast<double>(kAskAgain.count()))));
    for (int ask = 1; ask <= asks; ++ask) {
      if (changed_.wait_for(lock, kAskAgain, done) || ask == asks) break;
      lock.unlock();
      spdlog::warn("split: step {} not settled within {} s: sent again", s.n, kAskAgain.count());
      link_.send_step(s);
      lock.lock();
    }
    if (!done())
      throw std::runtime_error("the dialogue did not settle step " + std::to_string(n_) + " within " +
                               std::to_string(static_cast<int>(wait_s_)) + " s (is `dubravka component dialogue` running?)");
    if (g_component_stop) throw std::runtime_error("stopped");
  }
  Subscription subscribe(const std::string& p, Handler h, SubscribeOptions o = {}) override {
    return link_.subscribe(p, std::move(h), std::move(o));
  }
  void end_of_stream(const std::string& source) override { link_.end_of_stream(source); }
  void shutdown() override {}
  BusStats stats() const override { return link_.stats(); }
  std::uint64_t steps() const { return n_; }

 private:
  SplitLink& link_;
  bool lockstep_;
  double wait_s_;
  Subscription sub_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::uint64_t settled_ = 0;
  std::atomic<std::uint64_t> n_{0};
  SplitStep last_;  // the step in progress
};

}  // namespace

int run_input_component(const ComponentOptions& o) {
  const std::string who = "dubravka component " + o.name;
  if (o.session.empty() && (!o.cameras.empty() || !o.mics.empty() || !o.config.empty())) return run_live_inputs(o);
  if (o.session.empty()) {
    std::cerr << who << ": --session DIR, or live devices (--camera, --mic or --config), is required\n";
    return 2;
  }
  std::optional<Session> loaded = load_session_or_say(o.session, {}, who);
  if (!loaded) return 2;
  Session& session = *loaded;
  VirtualClock clock(session.start);
  SystemClock wall;
  std::unique_ptr<SplitLink> link = connect_or_say(o.bus, o.name, clock, who);
  if (!link) return 2;
  SteppingBus stepping(*link, o.lockstep, o.wait_s);
  // This run's name: a dialogue restarted in it resumes from its state saved in it, not another's.
  const std::string run = std::to_string(::getpid()) + "-" + std::to_string(to_ns(wall.now()));
  auto hello = [&] {
    return nlohmann::json{{"start_ns", to_ns(session.start)}, {"session", session.name}, {"run", run},
                          {"step", stepping.step_now()}};
  };
  link->carry_agent_voice_in();
  ReadyRoll roll;
  std::vector<Subscription> subs;
  subs.push_back(link->on_control([&](const SplitControl& c) {
    if (c.what == "join") {  // a component restarted mid-session: it needs the session's start
      spdlog::info("split: {} joins", c.from);
      link->send_control("hello", hello());
      return;
    }
    if (c.what != "ready") return;
    if (c.from == "dialogue" && c.detail.value("rejoined", false)) stepping.resend();
    roll.add(c.from);
  }));
  kiosk::KioskInputOptions io;
  io.perception = o.name != "asr";
  io.asr = o.name != "perception";
  io.faces = !o.no_faces;
  std::unique_ptr<kiosk::KioskInputs> inputs;
  try {
    inputs = std::make_unique<kiosk::KioskInputs>(*link, clock, session.cameras, session.microphones, io);
  } catch (const std::exception& e) {
    std::cerr << who << ": cannot start the input stages: " << e.what() << "\n";
    return 2;
  }
  if (o.lockstep) {
    // The dialogue and the realizer build their stages on the session's start, then say ready.
    std::vector<std::string> needed = {"dialogue", "realizer"};
    needed.insert(needed.end(), o.await.begin(), o.await.end());
    if (!await_ready(roll, *link, needed, hello, o.wait_s, g_component_stop, who)) return 1;
  }
  link->start_probes();
  ReplayOptions options;
  options.reader.audio_block = std::chrono::milliseconds(o.block_ms);
  options.speed = o.speed;
  options.wall = &wall;
  ReplayStats stats;
  int status = 0;
  try {
    stats = replay_session(session, stepping, clock, options);
    inputs->finish();
    if (o.lockstep) stepping.step(true);  // what the last recognition caused
  } catch (const std::exception& e) {
    std::cerr << who << ": " << e.what() << "\n";
    status = 1;
  }
  const kiosk::KioskInputStats in = inputs->stats();
  link->send_control("end", {{"frames", stats.frames},
                             {"audio_blocks", stats.audio_blocks},
                             {"audio_samples", stats.audio_samples},
                             {"played_ns", stats.played.count()},
                             {"steps", stepping.steps()},
                             {"perceived", in.frames},
                             {"utterances", in.utterances},
                             {"recognized", in.recognized},
                             {"unrecognized", in.unrecognized},
                             {"collisions", in.collisions},
                             {"problems", stats.problems.size()},
                             {"clock", mqtt::ClockSkew{o.name, link->skew()}}});
  for (const auto& d : stats.problems) std::cerr << d.to_string() << "\n";
  link->close(subs, std::cerr, who);
  std::cerr << fmt::format("{}: {} frames, {} audio blocks, {} lockstep steps\n", who, stats.frames, stats.audio_blocks,
                           stepping.steps());
  return status != 0 ? status : stats.problems.empty() ? 0 : 1;
}

}  // namespace dubravka::app
