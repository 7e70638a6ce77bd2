// `dubravka component dialogue` and `dubravka component realizer`: the kiosk's stages after the inputs,
// each in its own process, on the clock the inputs carry over the broker (split_link.hpp).
#include <atomic>
#include <condition_variable>
#include <iostream>
#include <mutex>
#include <optional>

#include <spdlog/spdlog.h>

#include "dubravka/core/behaviour_messages.hpp"
#include "dubravka/core/diagnostic.hpp"
#include "dubravka/core/message_types.hpp"
#include "dubravka/core/paths.hpp"
#include "dubravka/core/speech_messages.hpp"
#include "dubravka/core/time.hpp"
#include "dubravka/kiosk/kiosk.hpp"
#include "dubravka/mqtt/split_messages.hpp"
#include "split_component.hpp"
#include "split_link.hpp"

namespace dubravka::app {

using mqtt::SplitControl;
using mqtt::SplitStep;

namespace {

struct StageState {
  std::mutex mutex;
  std::condition_variable changed;
  std::optional<std::int64_t> start_ns;  // the session's start, from the inputs' hello
  std::atomic<bool> built{false};  // the stages exist: steps are for them
  bool done = false;
  std::uint64_t step = 0;  // the dialogue: the inputs' step in progress
  // The dialogue: the step it passed to the realizer and has no answer to yet, sent again to a
  // realizer that was restarted (it says ready again).
  std::optional<SplitStep> with_realizer;
  // The last answer sent (the dialogue's to the inputs, the realizer's to the dialogue): a step that
  // comes again (its answer lost with a broker that went away, split_inputs.cpp) gets it again.
  std::optional<SplitStep> answered;
  // The dialogue's saved state (retained, dialogue.state): the one found on the broker at the start,
  // and the last one sent. `run` and `joined_at` come from the inputs' hello.
  std::string run;
  std::uint64_t joined_at = 0;
  std::optional<mqtt::DialogueSnapshot> found;
  std::string saved;
};

// A dialogue started mid-run goes on from the state it saved in this run (issue 20: she does not
// greet the visitors a second time); any other is named and left alone.
void resume_from_saved(StageState& st, kiosk::KioskOptions& ko, const std::string& who) {
  if (!st.found) return;
  if (st.found->run != st.run || st.run.empty()) {
    std::cerr << who << ": the dialogue state on the broker is from another run (" << st.found->run << "): not used\n";
    return;
  }
  ko.resume_dialogue = st.found->state.dump();
  st.saved = ko.resume_dialogue;
  std::cerr << who << ": resuming from the dialogue state saved at step " << st.found->step << " round "
            << st.found->round << "\n";
}


}  // namespace

std::unique_ptr<kiosk::Kiosk> build_stage_or_say(Bus& bus, Clock& clock, const kiosk::KioskOptions& options, const std::string& who) {
  try {
    auto stage = std::make_unique<kiosk::Kiosk>(bus, clock, options);
    for (const std::string& w : stage->warnings()) std::cerr << who << ": " << w << "\n";
    return stage;
  } catch (const InputError& e) {
    std::cerr << who << ": the dialogue script cannot be used:\n";
    for (const auto& d : e.diagnostics()) std::cerr << d.to_string() << "\n";
  } catch (const std::exception& e) {
    std::cerr << who << ": " << e.what() << "\n";
  }
  return nullptr;
}

int run_stage_component(const ComponentOptions& o) {
  if (o.live) return run_live_stage(o);
  const std::string who = "dubravka component " + o.name;
  const bool is_dialogue = o.name == "dialogue";
  VirtualClock clock;
  std::unique_ptr<SplitLink> link = connect_or_say(o.bus, o.name, clock, who);
  if (!link) return 2;
  if (is_dialogue)
    link->follow({"inputs", "perception", "asr"});
  else
    link->follow({"dialogue"});
  StageState st;
  std::unique_ptr<kiosk::Kiosk> kiosk;
  // Started mid-session (the inputs were past step 0): the inputs send the step in progress again.
  auto send_ready = [&] {
    link->send_control("ready", st.joined_at > 0 ? nlohmann::json{{"rejoined", true}} : nlohmann::json::object());
  };
  // After each answer, before it goes out: the dialogue's state when it has changed (retained).
  auto save = [&](const SplitStep& answer) {
    std::string now_state = kiosk->dialogue_snapshot();
    if (now_state == st.saved) return;
    st.saved = std::move(now_state);
    link->publish(make_message(mqtt::DialogueSnapshot{st.run, answer.n, answer.round, nlohmann::json::parse(st.saved)},
                               o.name, clock.now(), clock));
  };
  std::vector<Subscription> subs;
  subs.push_back(link->on_control([&](const SplitControl& c) {
    std::unique_lock lock(st.mutex);
    if (c.what == "hello" && is_source_role(c.from)) {
      if (!st.start_ns) {
        st.start_ns = c.detail.value("start_ns", std::int64_t{0});
        st.run = c.detail.value("run", std::string());
        st.joined_at = c.detail.value("step", std::uint64_t{0});
        st.changed.notify_all();
      } else if (st.built) {
        lock.unlock();
        send_ready();  // the inputs ask until everyone has answered
      }
    } else if (c.what == "ready" && is_dialogue && c.from == "realizer" && st.with_realizer) {
      SplitStep again = *st.with_realizer;
      lock.unlock();
      spdlog::warn("split: the realizer is back: step {} round {} sent again", again.n, again.round);
      link->send_step(again);
    } else if (c.what == "end" && (is_dialogue ? is_source_role(c.from) : c.from == "dialogue") && st.built) {
      lock.unlock();
      link->send_control("end", stage_end_detail(*kiosk, is_dialogue, *link));
      lock.lock();
      st.done = true;
      st.changed.notify_all();
    }
  }));
  if (!is_dialogue) link->carry_agent_voice_out();  // to the inputs' echo suppression and the render's sound track
  auto remember = [&](const SplitStep& sent) {
    std::lock_guard lock(st.mutex);
    if (sent.settled)
      st.with_realizer.reset();
    else
      st.with_realizer = sent;
  };
  SubscribeOptions now;
  now.delivery = Delivery::Inline;
  now.name = "split step";
  subs.push_back(link->subscribe(std::string(SplitStep::kType), [&](const Message& m) {
    const auto* s = m.get<SplitStep>();
    if (!s || s->settled || !st.built) return;
    if (m.origin > clock.now()) clock.set(m.origin);
    SplitStep answer;
    answer.n = s->n;
    answer.frame = s->frame;
    answer.round = s->round;
    auto again = [&](const SplitStep& last) {
      spdlog::warn("split: step {} round {} came again: answer sent again", s->n, s->round);
      link->send_step(last);
    };
    if (!is_dialogue) {
      if (s->from != "dialogue") return;
      if (st.answered && st.answered->n == s->n && st.answered->round == s->round) return again(*st.answered);
      if (s->frame && s->round == 0) kiosk->tick();  // the realizer's update and the poses of this frame
      st.answered = answer;
      link->send_step(answer);
      return;
    }
    if (is_source_role(s->from) && s->n <= st.step) {
      if (s->n < st.step) return;
      // The inputs did not hear the end of this step: the realizer's round or the settled answer again.
      std::unique_lock lock(st.mutex);
      const std::optional<SplitStep> pending = st.with_realizer;
      lock.unlock();
      if (pending) return again(*pending);
      if (st.answered) again(*st.answered);
    } else if (is_source_role(s->from)) {
      st.step = s->n;
      if (s->frame) kiosk->tick();  // the script's timers
      // Only what the dialogue said, or a frame's realizer update, needs the realizer's round.
      answer.settled = link->take_sent() == 0 && !s->frame;
      remember(answer);
      save(answer);
      st.answered = answer;
      link->send_step(answer);
    } else if (s->from == "realizer" && s->n == st.step) {
      {
        std::lock_guard lock(st.mutex);  // only the answer to the round asked for (not one sent again)
        if (!st.with_realizer || st.with_realizer->n != s->n || st.with_realizer->round != s->round) return;
      }
      // The realizer's feedback may have made the dialogue say more: then one more round.
      answer.round = s->round + 1;
      answer.frame = false;
      answer.settled = link->take_sent() == 0;
      remember(answer);
      save(answer);
      st.answered = answer;
      link->send_step(answer);
    }
  }, now));

  if (is_dialogue) {
    now.name = "split saved dialogue";
    subs.push_back(link->subscribe(std::string(mqtt::DialogueSnapshot::kType), [&](const Message& m) {
      std::lock_guard lock(st.mutex);
      if (const auto* d = m.get<mqtt::DialogueSnapshot>(); d && !st.built) st.found = *d;
    }, now));
    link->mqtt().take_retained();  // the state a dialogue of this kiosk saved last, if any
    // Ended cleanly, it leaves no state behind for a later run to find (killed, it does: its restart resumes).
    link->mqtt().clear_retained_at_shutdown(std::string(mqtt::DialogueSnapshot::kType));
  }
  std::cerr << who << ": waiting for the inputs' hello on " << link->mqtt().prefix() << "\n";
  {
    std::unique_lock lock(st.mutex);
    // A component restarted mid-session asks the inputs for their hello again ("join").
    for (int i = 0; !st.start_ns && !g_component_stop; ++i) {
      if (i % 5 == 4) {
        lock.unlock();
        link->send_control("join");
        lock.lock();
      }
      st.changed.wait_for(lock, std::chrono::milliseconds(100));
    }
    if (g_component_stop) return 0;
    clock.set(from_ns(*st.start_ns));
  }
  kiosk::KioskOptions ko = stage_options(o, is_dialogue);
  if (is_dialogue) {
    std::lock_guard lock(st.mutex);
    resume_from_saved(st, ko, who);
  }
  kiosk = build_stage_or_say(*link, clock, ko, who);
  if (!kiosk) return 2;
  st.built = true;
  send_ready();
  link->start_probes();
  {
    std::unique_lock lock(st.mutex);
    while (!st.done && !g_component_stop) st.changed.wait_for(lock, std::chrono::milliseconds(100));
  }
  link->close(subs, std::cerr, who);
  say_stage_done(*kiosk, is_dialogue, who);
  return 0;
}

kiosk::KioskOptions stage_options(const ComponentOptions& o, bool is_dialogue) {
  kiosk::KioskOptions ko;
  ko.script = o.script.empty() ? project_dir() / "scripts/dubrovnik.aiml" : std::filesystem::path(o.script);
  ko.voice = o.voice;
  ko.timing = o.timing;
  ko.dialogue = is_dialogue;
  ko.realizer = !is_dialogue;
  ko.pose_fps = is_dialogue ? 0 : 25;
  return ko;
}

nlohmann::json stage_end_detail(kiosk::Kiosk& kiosk, bool is_dialogue, SplitLink& link) {
  nlohmann::json detail = {{"clock", mqtt::ClockSkew{link.role(), link.skew()}}};
  if (is_dialogue) detail.update({{"state", kiosk.dialogue_state()}, {"utterances", kiosk.spoken_count()}});
  return detail;
}

void say_stage_done(kiosk::Kiosk& kiosk, bool is_dialogue, const std::string& who) {
  // One write (the components share standard error: see SplitLink::report).
  std::string line = who + ": done";
  if (is_dialogue) line += fmt::format(", {} utterance(s), state {}", kiosk.spoken_count(), kiosk.dialogue_state());
  std::cerr << line + "\n";
}

}  // namespace dubravka::app
