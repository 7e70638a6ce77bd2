#include "dubravka/realizer/realizer.hpp"

#include <algorithm>
#include <set>
#include <sstream>

#include "dubravka/core/message.hpp"
#include "dubravka/core/message_types.hpp"
#include "dubravka/realizer/bml_parser.hpp"
#include "dubravka/realizer/sync_ref.hpp"
#include "scheduled.hpp"

namespace dubravka::realizer {

using detail::Event;
using detail::kKeepDone;

Realizer::Realizer(Clock& clock, const SpeechTiming& speech, RealizerOptions options)
    : clock_(clock), speech_(speech), options_(std::move(options)), epoch_(options_.epoch.value_or(clock.now())) {}

Realizer::~Realizer() {
  for (Subscription& s : subscriptions_) s.unsubscribe();
}

double Realizer::global_seconds(TimePoint t) const { return to_seconds(t - epoch_); }

std::vector<std::string> Realizer::submit(std::string_view xml, BmlPriority priority, std::string_view source) {
  std::vector<std::string> ids;
  ParseResult parsed = parse_bml(xml, source);
  {
    std::lock_guard lock(mutex_);
    double now = global_seconds(clock_.now());
    for (const Warning& w : parsed.warnings) emit(nullptr, warning_feedback(w.id, w, now, options_.character));
    for (BlockSpec& spec : parsed.blocks) {
      if (Scheduled* existing = find_active(spec.id)) {
        (void)existing;
        Warning w{spec.id, std::string(warning::kCannotCreateBehaviour), "block " + spec.id + " is still active: the new one is ignored", spec.pos};
        emit(nullptr, warning_feedback(spec.id, w, now, spec.character.empty() ? options_.character : spec.character));
        continue;
      }
      std::string id = spec.id;
      PlannerOptions planner = options_.planner;
      planner.external = external_syncs(spec, priority);
      PlannedBlock plan = plan_block(std::move(spec), speech_, planner);
      bool ok = !plan.failed;
      schedule(std::move(plan), priority, false);
      if (ok && find_active(id)) ids.push_back(id);
    }
  }
  dispatch();
  return ids;
}

// Cross-block references are resolved against the times the other block is scheduled for, relative to
// now, which is when a merging block starts. An appended or preplanned block starts at a time not known
// yet, and a paused or waiting block has no fixed times: those references are refused with the reason.
ExternalSyncLookup Realizer::external_syncs(const BlockSpec& spec, BmlPriority priority) {
  bool merges = priority != BmlPriority::Normal || spec.composition == "MERGE" || spec.composition == "REPLACE";
  if (spec.preplan && priority != BmlPriority::Interrupt) merges = false;
  TimePoint now = clock_.now();
  return [this, merges, now](const SyncRef& ref, std::string& why) -> std::optional<double> {
    if (!merges) {
      why = "the start of an appended or preplanned block is not known when it is planned";
      return std::nullopt;
    }
    const Scheduled* other = find_active(ref.block);
    if (!other) {
      why = "no such block is scheduled (or it has ended)";
      return std::nullopt;
    }
    if (other->paused() || other->waiting || other->held) {
      why = "its timing is not fixed while it is paused or waiting";
      return std::nullopt;
    }
    const PlannedBehaviour* behaviour = other->plan.find(ref.behaviour);
    const PlannedSync* sync = behaviour ? behaviour->find(ref.sync) : nullptr;
    if (!sync) {
      why = behaviour ? ref.behaviour + " has no sync point '" + ref.sync + "'" : "it has no behaviour '" + ref.behaviour + "'";
      return std::nullopt;
    }
    return to_seconds(other->at(sync->time) - now);
  };
}

bool Realizer::play_element(std::string_view element_xml) {
  bool ok = false;
  {
    std::lock_guard lock(mutex_);
    std::string id = "element" + std::to_string(++next_element_);
    std::string xml = "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"" + id + "\">" + std::string(element_xml) + "</bml>";
    ParseResult parsed = parse_bml(xml, "<element>");
    if (parsed.blocks.size() == 1 && !parsed.blocks[0].behaviours.empty()) {
      PlannedBlock plan = plan_block(std::move(parsed.blocks[0]), speech_, options_.planner);
      ok = !plan.failed && !plan.behaviours.empty();
      if (ok) schedule(std::move(plan), BmlPriority::Merge, true);
    }
  }
  dispatch();
  return ok;
}

void Realizer::schedule(PlannedBlock plan, BmlPriority priority, bool silent) {
  TimePoint now = clock_.now();
  auto block = std::make_unique<Scheduled>();
  Scheduled& b = *block;
  b.character = plan.source.character.empty() ? options_.character : plan.source.character;
  b.plan = std::move(plan);
  b.seq = next_seq_++;
  b.submitted = now;
  b.start = now;
  b.silent = silent;
  b.high_priority = priority == BmlPriority::Interrupt;
  b.held = b.plan.source.preplan && !b.high_priority;
  double gnow = global_seconds(now);
  for (const Warning& w : b.plan.warnings) emit(&b, warning_feedback(b.plan.id(), w, gnow, b.character));
  if (b.plan.failed) return;

  for (const std::string& target : b.plan.source.interrupts)
    if (Scheduled* victim = find_active(target)) end_now(*victim, "interrupted by " + b.plan.id());
  std::string composition = priority == BmlPriority::Normal ? b.plan.source.composition : "MERGE";
  if (b.high_priority) {
    for (auto& other : blocks_) {
      if (other->active() && other->high_priority) {
        emit(&b, warning_feedback(b.plan.id(), {b.plan.id(), std::string(warning::kImpossibleToSchedule),
                                                "high-priority block " + other->plan.id() + " is still running: " + b.plan.id() + " ignored", {}},
                                  gnow, b.character));
        return;
      }
    }
    for (auto& other : blocks_)
      if (other->active()) set_paused(*other, false, b.plan.id());
  } else if (composition == "REPLACE") {
    for (auto& other : blocks_)
      if (other->active() && !other->high_priority) end_now(*other, "replaced by " + b.plan.id());
  } else if (composition == "APPEND") {
    for (auto& other : blocks_)
      if (other->active()) b.after.push_back(other->plan.id());
  } else if (composition == "APPEND-AFTER") {
    for (const std::string& id : b.plan.source.append_after)
      if (find_active(id)) b.after.push_back(id);
  }
  // bmla:chunkAfter: the next chunk of an incremental utterance follows on without waiting for the
  // previous chunk's retractions (AsapRealizer's chunking); it overrides the composition.
  if (!b.high_priority && !b.plan.source.chunk_after.empty()) {
    b.after.clear();
    for (const std::string& id : b.plan.source.chunk_after)
      if (find_active(id)) b.after.push_back(id);
    b.chunk = !b.after.empty();
  }

  b.interrupted.assign(b.plan.behaviours.size(), 0);
  if (composition == "MERGE" && !b.high_priority && !b.held && !b.chunk) resolve_body_conflicts(b);
  for (std::size_t i = 0; i < b.plan.behaviours.size(); ++i) {
    const PlannedBehaviour& pb = b.plan.behaviours[i];
    for (std::size_t s = 0; s < pb.syncs.size(); ++s)
      if (pb.syncs[s].reported) b.events.push_back({pb.syncs[s].time, static_cast<int>(i), static_cast<int>(s)});
  }
  std::stable_sort(b.events.begin(), b.events.end(), [](const Event& x, const Event& y) { return x.local < y.local; });
  b.end_local = b.plan.duration;
  blocks_.push_back(std::move(block));
  reschedule_appends();
  if (!b.waiting && !b.held) predict(b);
  prune_done();
}

void Realizer::predict(Scheduled& b) {
  b.predicted = true;
  emit(&b, prediction_feedback(b.plan, global_seconds(b.start), global_seconds(clock_.now()), b.character));
}

Realizer::Scheduled* Realizer::find_active(const std::string& id) {
  for (auto& b : blocks_)
    if (b->active() && b->plan.id() == id) return b.get();
  return nullptr;
}

void Realizer::prune_done() {
  std::size_t done = 0;
  for (auto& b : blocks_) done += !b->active();
  if (done <= kKeepDone) return;
  std::size_t remove = done - kKeepDone;
  std::erase_if(blocks_, [&](const std::unique_ptr<Scheduled>& b) {
    if (remove == 0 || b->active()) return false;
    --remove;
    return true;
  });
}

namespace {

// When block b's next thing happens: its start, its next unreported sync point, or its end.
std::optional<TimePoint> next_of(const Realizer::Scheduled& b) {
  if (!b.active() || b.paused() || b.waiting || b.held) return std::nullopt;
  if (!b.started) return b.start;
  std::size_t i = b.next;
  while (i < b.events.size() && b.interrupted[static_cast<std::size_t>(b.events[i].behaviour)]) ++i;
  if (i < b.events.size()) return b.at(b.events[i].local);
  return b.at(b.end_local);
}

}  // namespace

void Realizer::process_due(TimePoint now) {
  while (true) {
    Scheduled* best = nullptr;
    TimePoint best_time{};
    for (auto& bp : blocks_) {
      std::optional<TimePoint> t = next_of(*bp);
      if (t && *t <= now && (!best || *t < best_time)) best = bp.get(), best_time = *t;
    }
    if (!best) return;
    Scheduled& b = *best;
    double global = global_seconds(best_time);
    if (!b.started) {
      b.started = true;
      b.state = BlockState::Running;
      emit(&b, block_progress(b.plan.id(), true, global, b.character));
      if (b.chunk) take_over_from_chunks(b);
      for (const std::string& id : b.plan.source.on_start) activate_locked(id);
      continue;
    }
    while (b.next < b.events.size() && b.interrupted[static_cast<std::size_t>(b.events[b.next].behaviour)]) ++b.next;
    if (b.next < b.events.size()) {
      const Event& e = b.events[b.next++];
      const PlannedBehaviour& pb = b.plan.behaviours[static_cast<std::size_t>(e.behaviour)];
      const PlannedSync& sync = pb.syncs[static_cast<std::size_t>(e.sync)];
      emit(&b, sync_point_progress(b.plan.id(), pb.id(), sync.name, sync.time, global, b.character));
      if (pb.type() == BehaviourType::Emit) emit(&b, emit_event(b.plan.id(), *pb.spec, global, b.character));
      if (pb.type() == BehaviourType::Activate && sync.name == "start") {
        std::istringstream targets(pb.spec->attribute("target"));
        for (std::string target; targets >> target;) activate_locked(target);
      }
      if (pb.type() == BehaviourType::Interrupt && sync.name == "start") {
        std::istringstream targets(pb.spec->attribute("target"));
        for (std::string target; targets >> target;)
          if (Scheduled* victim = find_active(target); victim && victim != &b) interrupt_by(*victim, b, pb);
        reschedule_appends();
      }
      continue;
    }
    emit(&b, block_progress(b.plan.id(), false, global, b.character));
    b.state = BlockState::Done;
    b.ended = best_time;
    if (b.high_priority)
      for (auto& other : blocks_) set_unpaused(*other, false, b.plan.id());
    reschedule_appends();
  }
}

void Realizer::update() {
  {
    std::lock_guard lock(mutex_);
    process_due(clock_.now());
  }
  dispatch();
}

std::optional<TimePoint> Realizer::next_event_time() const {
  std::lock_guard lock(mutex_);
  std::optional<TimePoint> best;
  for (auto& b : blocks_)
    if (auto t = next_of(*b); t && (!best || *t < *best)) best = t;
  return best;
}

bool Realizer::idle() const {
  std::lock_guard lock(mutex_);
  return std::none_of(blocks_.begin(), blocks_.end(), [](const auto& b) { return b->active(); });
}

std::optional<BehaviourSpec> Realizer::behaviour_spec(const std::string& block, const std::string& behaviour) const {
  std::lock_guard lock(mutex_);
  for (auto it = blocks_.rbegin(); it != blocks_.rend(); ++it) {
    if ((*it)->plan.id() != block) continue;
    for (const PlannedBehaviour& pb : (*it)->plan.behaviours)
      if (pb.id() == behaviour) return *pb.spec;
  }
  return std::nullopt;
}

std::optional<BlockState> Realizer::state(const std::string& block) const {
  std::lock_guard lock(mutex_);
  std::optional<BlockState> found;
  for (auto& b : blocks_)
    if (b->plan.id() == block) found = b->state;  // the latest block with that id
  return found;
}

std::vector<ActiveBehaviour> Realizer::active_behaviours() const {
  std::lock_guard lock(mutex_);
  std::vector<ActiveBehaviour> out;
  TimePoint now = clock_.now();
  for (auto& b : blocks_) {
    if (b->state != BlockState::Running) continue;
    for (std::size_t i = 0; i < b->plan.behaviours.size(); ++i) {
      const PlannedBehaviour& pb = b->plan.behaviours[i];
      if (b->interrupted[i] || b->at(pb.start()) > now || b->at(pb.end()) < now) continue;
      ActiveBehaviour a{b->plan.id(), pb.id(), pb.type(), pb.spec->attributes, pb.syncs, pb.body_parts};
      for (PlannedSync& s : a.syncs) s.time = global_seconds(b->at(s.time));
      out.push_back(std::move(a));
    }
  }
  return out;
}

int Realizer::add_observer(FeedbackObserver observer, bool notices) {
  std::lock_guard lock(mutex_);
  observers_.emplace(next_observer_, std::make_pair(std::move(observer), notices));
  return next_observer_++;
}

void Realizer::remove_observer(int handle) {
  std::lock_guard lock(mutex_);
  observers_.erase(handle);
}

void Realizer::attach(Bus& bus) {
  SubscribeOptions options;
  options.name = "realizer";
  options.delivery = Delivery::Inline;
  subscriptions_.push_back(bus.subscribe(
      std::string(types::kBml),
      [this](const Message& m) {
        if (const BmlRequest* request = m.get<BmlRequest>()) submit(request->xml, request->priority, "output.bml");
      },
      options));
  add_observer([this, &bus](const Feedback& f) {
    RealizerFeedback payload{f.kind, f.block, f.id, f.xml};
    // The origin is when the event happens on the realizer's time base (a speech's start: its first
    // audio sample), not the frame that happened to report it; never in the future.
    TimePoint now = clock_.now(), planned = epoch_ + from_seconds(f.global_time);
    bus.publish(make_message(std::move(payload), "realizer", std::min(planned, now), clock_));
  });
}

void Realizer::emit(const Scheduled* block, Feedback feedback) {
  if (block && block->silent) return;  // playBMLElement: no feedback, as in RealActor
  pending_.push_back(std::move(feedback));
}

// Observers run outside the lock, so they may call back into the realizer.
void Realizer::dispatch() {
  std::vector<Feedback> feedback;
  std::vector<std::pair<FeedbackObserver, bool>> observers;
  {
    std::lock_guard lock(mutex_);
    feedback.swap(pending_);
    for (auto& [handle, observer] : observers_) observers.push_back(observer);
  }
  for (const Feedback& f : feedback) {
    const bool notice = f.kind == "blockPaused" || f.kind == "blockResumed";
    for (const auto& [o, notices] : observers)
      if (notices || !notice) o(f);
  }
}

}  // namespace dubravka::realizer
