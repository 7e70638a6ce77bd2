// The realizer's control side: ending, pausing and resuming blocks, appends following their
// predecessors, interrupts (whole blocks or some behaviours), activation, and speech retimed to its real times.
#include <algorithm>
#include <set>
#include <sstream>

#include "dubravka/realizer/feedback.hpp"
#include "scheduled.hpp"

namespace dubravka::realizer {

using detail::Event;

void Realizer::end_now(Scheduled& b, const std::string& why) {
  if (!b.active()) return;
  TimePoint now = clock_.now();
  if (b.started) {
    emit(&b, block_progress(b.plan.id(), false, global_seconds(now), b.character));
  } else {
    emit(&b, warning_feedback(b.plan.id(), {b.plan.id(), std::string(warning::kImpossibleToSchedule),
                                            "block " + b.plan.id() + " " + std::string(RealizerFeedback::kRemovedBeforeStarted) + ": " + why, {}},
                              global_seconds(now), b.character));
  }
  b.state = BlockState::Done;
  b.ended = now;
  // What a high-priority block paused goes on when it ends, however it ends (a bmla:interrupt too).
  if (b.high_priority)
    for (auto& other : blocks_) set_unpaused(*other, false, b.plan.id());
}

void Realizer::set_paused(Scheduled& b, bool user, const std::string& suspended_by) {
  if (!b.active()) return;
  bool was = b.paused();
  if (user) b.user_paused = true;
  if (!suspended_by.empty()) b.suspended_by = suspended_by;
  if (!was && b.paused()) {
    b.paused_since = clock_.now();
    b.state = BlockState::Paused;
    if (b.started) emit(&b, {"blockPaused", b.plan.id(), b.plan.id() + ":paused", global_seconds(b.paused_since), ""});
  }
}

void Realizer::set_unpaused(Scheduled& b, bool user, const std::string& suspended_by) {
  if (!b.active() || !b.paused()) return;
  if (user) b.user_paused = false;
  if (!suspended_by.empty() && b.suspended_by == suspended_by) b.suspended_by.clear();
  if (b.paused()) return;
  TimePoint now = clock_.now();
  // A pending block whose start had not come yet keeps its start, unless the pause went past it.
  if (b.started) {
    b.start += now - b.paused_since;
    emit(&b, {"blockResumed", b.plan.id(), b.plan.id() + ":resumed", global_seconds(now), ""});
  } else if (b.start < now) {
    b.start = now;
  }
  b.state = b.started ? BlockState::Running : BlockState::Pending;
  predict(b);
}

void Realizer::reschedule_appends() {
  for (auto& bp : blocks_) {
    Scheduled& b = *bp;
    if (!b.active() || b.started || b.after.empty() || b.paused()) continue;
    bool waiting = false;
    TimePoint start = b.submitted;
    for (const std::string& id : b.after) {
      for (auto& other : blocks_) {
        if (other.get() == &b || other->plan.id() != id || other->seq > b.seq) continue;
        if (other->active() && (other->paused() || other->waiting || other->held)) waiting = true;
        TimePoint end = other->active() ? other->at(b.chunk ? chunk_point(*other) : other->end_local) : other->ended;
        start = std::max(start, end);
      }
    }
    bool changed = waiting != b.waiting || (!waiting && start != b.start);
    b.waiting = waiting;
    if (!waiting) b.start = start;
    if (changed && !waiting && b.predicted) predict(b);
  }
}

// bmla:interrupt: the whole target block, or only the behaviours in `include` (all but those in
// `exclude`). A block left with nothing running ends now.
void Realizer::interrupt_by(Scheduled& victim, const Scheduled& by, const PlannedBehaviour& interrupt) {
  auto ids = [](const std::string& list) {
    std::set<std::string> out;
    std::istringstream in(list);
    for (std::string id; in >> id;) out.insert(id);
    return out;
  };
  const std::set<std::string> include = ids(interrupt.spec->attribute("include"));
  const std::set<std::string> exclude = ids(interrupt.spec->attribute("exclude"));
  const std::string why = "interrupted by " + by.plan.id() + ":" + interrupt.id();
  if (include.empty() && exclude.empty()) return end_now(victim, why);
  for (std::size_t j = 0; j < victim.plan.behaviours.size(); ++j) {
    const std::string& id = victim.plan.behaviours[j].id();
    bool hit = include.empty() ? !exclude.count(id) : include.count(id) && !exclude.count(id);
    if (hit && !victim.interrupted[j]) stop_behaviour(victim, j);
  }
  if (std::all_of(victim.interrupted.begin(), victim.interrupted.end(), [](char c) { return c != 0; })) end_now(victim, why);
}

void Realizer::pause() {
  {
    std::lock_guard lock(mutex_);
    for (auto& b : blocks_)
      if (b->active() && !b->high_priority) set_paused(*b, true, {});
    reschedule_appends();
  }
  dispatch();
}

void Realizer::resume() {
  {
    std::lock_guard lock(mutex_);
    for (auto& b : blocks_)
      if (b->active()) set_unpaused(*b, true, {});
    reschedule_appends();
  }
  dispatch();
}

void Realizer::stop_delete() {
  {
    std::lock_guard lock(mutex_);
    for (auto& b : blocks_)
      if (b->active() && !b->high_priority) end_now(*b, "stopped");
    reschedule_appends();
  }
  dispatch();
}

bool Realizer::interrupt_block(const std::string& id) {
  bool found = false;
  {
    std::lock_guard lock(mutex_);
    if (Scheduled* b = find_active(id)) {
      found = true;
      std::string suspender = b->high_priority ? id : std::string();
      end_now(*b, "interrupted");
      if (!suspender.empty())
        for (auto& other : blocks_) set_unpaused(*other, false, suspender);
      reschedule_appends();
    }
  }
  dispatch();
  return found;
}

bool Realizer::interrupt_behaviour(const std::string& block, const std::string& behaviour) {
  bool found = false;
  {
    std::lock_guard lock(mutex_);
    if (Scheduled* b = find_active(block)) {
      for (std::size_t i = 0; i < b->plan.behaviours.size(); ++i) {
        if (b->plan.behaviours[i].id() == behaviour && !b->interrupted[i]) {
          stop_behaviour(*b, i);
          found = true;
        }
      }
      if (found) reschedule_appends();
    }
  }
  dispatch();
  return found;
}

// The behaviour reports nothing more; the block now ends with what is left of it.
void Realizer::stop_behaviour(Scheduled& b, std::size_t index) {
  b.interrupted[index] = 1;
  double now_local = to_seconds(clock_.now() - b.start);
  double end = b.started ? std::max(0.0, now_local) : 0.0;
  for (std::size_t i = 0; i < b.plan.behaviours.size(); ++i)
    if (!b.interrupted[i]) end = std::max(end, b.plan.behaviours[i].end());
  b.end_local = end;
}

// Whether `b` holds a bmla:interrupt of block `target` (its behaviours will be stopped anyway).
bool Realizer::interrupts(const Scheduled& b, const std::string& target) const {
  for (const PlannedBehaviour& pb : b.plan.behaviours) {
    if (pb.type() != BehaviourType::Interrupt) continue;
    std::istringstream targets(pb.spec->attribute("target"));
    for (std::string t; targets >> t;)
      if (t == target) return true;
  }
  return false;
}

bool Realizer::activate(const std::string& block) {
  bool found;
  {
    std::lock_guard lock(mutex_);
    found = activate_locked(block);
  }
  dispatch();
  return found;
}

bool Realizer::activate_locked(const std::string& id) {
  Scheduled* b = find_active(id);
  if (!b || !b->held) return false;
  b->held = false;
  b->start = std::max(b->start, clock_.now());
  reschedule_appends();
  if (!b->waiting) predict(*b);
  return true;
}

namespace {
// The timing of one speech replaced by its real times; every other speech as before.
class RetimedSpeech final : public SpeechTiming {
 public:
  RetimedSpeech(const SpeechTiming& base, const BehaviourSpec& speech, const SpeechTimes& actual)
      : base_(base), speech_(speech), actual_(actual) {}
  SpeechTimes time(const std::vector<std::string>& words, const std::string& audio_file) const override {
    if (words == speech_.words && audio_file == speech_.audio_file && actual_.word_starts.size() == words.size()) return actual_;
    return base_.time(words, audio_file);
  }

 private:
  const SpeechTiming& base_;
  const BehaviourSpec& speech_;
  const SpeechTimes& actual_;
};
}  // namespace

void Realizer::report_failure(const std::string& block, const std::string& behaviour, std::string_view type, const std::string& text) {
  {
    std::lock_guard lock(mutex_);
    const Scheduled* b = find_active(block);
    Warning w{block + ":" + behaviour, std::string(type), text, {}};
    emit(b, warning_feedback(block, w, global_seconds(clock_.now()), b ? b->character : options_.character));
  }
  dispatch();
}

bool Realizer::retime_speech(const std::string& block, const std::string& behaviour, const SpeechTimes& actual) {
  bool found = false;
  {
    std::lock_guard lock(mutex_);
    Scheduled* b = find_active(block);
    const PlannedBehaviour* speech = nullptr;
    if (b)
      for (const PlannedBehaviour& pb : b->plan.behaviours)
        if (pb.id() == behaviour && pb.type() == BehaviourType::Speech) speech = &pb;
    if (b && speech && actual.word_starts.size() == speech->spec->words.size()) {
      RetimedSpeech timing(speech_, *speech->spec, actual);
      PlannedBlock again = plan_block(b->plan.source, timing, options_.planner);
      if (!again.failed) {
        found = true;
        double now_local = b->started ? to_seconds(clock_.now() - b->start) : 0.0;
        std::vector<std::vector<char>> reported(b->plan.behaviours.size());
        for (std::size_t i = 0; i < b->plan.behaviours.size(); ++i) reported[i].assign(b->plan.behaviours[i].syncs.size(), 0);
        for (std::size_t e = 0; e < b->next && e < b->events.size(); ++e)
          reported[static_cast<std::size_t>(b->events[e].behaviour)][static_cast<std::size_t>(b->events[e].sync)] = 1;
        // The new plan may place the speech elsewhere in the block; it has started where it was.
        double shift = 0;
        if (const PlannedBehaviour* fresh_speech = again.find(behaviour)) shift = speech->start() - fresh_speech->start();
        for (std::size_t i = 0; i < b->plan.behaviours.size(); ++i) {
          PlannedBehaviour& pb = b->plan.behaviours[i];
          const PlannedBehaviour* fresh = again.find(pb.id());
          if (!fresh) continue;
          for (std::size_t s = 0; s < pb.syncs.size(); ++s) {
            if (reported[i][s]) continue;
            if (const PlannedSync* ns = fresh->find(pb.syncs[s].name)) pb.syncs[s].time = std::max(ns->time + shift, now_local);
          }
        }
        for (std::size_t e = b->next; e < b->events.size(); ++e) {
          Event& ev = b->events[e];
          ev.local = b->plan.behaviours[static_cast<std::size_t>(ev.behaviour)].syncs[static_cast<std::size_t>(ev.sync)].time;
        }
        std::stable_sort(b->events.begin() + static_cast<std::ptrdiff_t>(std::min(b->next, b->events.size())), b->events.end(),
                         [](const Event& x, const Event& y) { return x.local < y.local; });
        double end = b->started ? std::max(0.0, now_local) : 0.0;
        b->plan.duration = 0;
        for (std::size_t i = 0; i < b->plan.behaviours.size(); ++i) {
          b->plan.duration = std::max(b->plan.duration, b->plan.behaviours[i].end());
          if (!b->interrupted[i]) end = std::max(end, b->plan.behaviours[i].end());
        }
        b->end_local = end;
        reschedule_appends();
        if (b->predicted) predict(*b);
      }
    }
  }
  dispatch();
  return found;
}

}  // namespace dubravka::realizer
