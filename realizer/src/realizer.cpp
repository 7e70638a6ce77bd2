#include "dubravka/realizer/realizer.hpp"

#include <algorithm>
#include <set>
#include <sstream>

#include "dubravka/core/message.hpp"
#include "dubravka/core/message_types.hpp"
#include "dubravka/realizer/bml_parser.hpp"
#include "dubravka/realizer/sync_ref.hpp"

namespace dubravka::realizer {

namespace {
constexpr double kOverlapTolerance = 0.001;  // behaviours that merely touch do not conflict
constexpr std::size_t kKeepDone = 64;        // finished blocks kept for state() queries

struct Event {
  double local;  // seconds from block start
  int behaviour;
  int sync;
};
}  // namespace

struct Realizer::Scheduled {
  PlannedBlock plan;
  std::string character;
  std::uint64_t seq = 0;
  TimePoint submitted;
  TimePoint start;
  double end_local = 0;
  BlockState state = BlockState::Pending;
  bool started = false;
  bool high_priority = false;
  bool silent = false;
  bool user_paused = false;
  std::string suspended_by;  // the high-priority block that paused this one
  TimePoint paused_since;
  bool waiting = false;      // APPEND whose predecessor is paused: start unknown
  bool held = false;         // preplanned: waits for an activation
  bool predicted = false;
  bool chunk = false;              // bmla:chunkAfter: starts at the predecessors' chunk_point()
  std::vector<std::string> after;  // APPEND / APPEND-AFTER / chunkAfter predecessors
  std::vector<Event> events;
  std::size_t next = 0;
  std::vector<char> interrupted;  // per behaviour
  TimePoint ended;

  bool active() const { return state != BlockState::Done; }
  bool paused() const { return user_paused || !suspended_by.empty(); }
  TimePoint at(double local) const { return start + from_seconds(local); }
};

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

namespace {

// A behaviour that only refers to absolute times (or nothing), and that no other behaviour or constraint
// of its block refers to, can move without breaking the author's synchronisation.
bool movable(const PlannedBlock& plan, const PlannedBehaviour& behaviour) {
  if (behaviour.type() == BehaviourType::Speech) return false;
  for (const auto& [name, text] : behaviour.spec->syncs) {
    auto ref = parse_sync_ref(text);
    if (!ref || !ref->absolute() || !ref->block.empty()) return false;
  }
  auto names_it = [&](const std::string& text) {
    auto ref = parse_sync_ref(text);
    return ref && ref->behaviour == behaviour.id() && (ref->block.empty() || ref->block == plan.id());
  };
  for (const BehaviourSpec& other : plan.source.behaviours)
    for (const auto& [name, text] : other.syncs)
      if (names_it(text)) return false;
  for (const ConstraintSpec& c : plan.source.constraints) {
    if (names_it(c.ref)) return false;
    for (const std::string& text : c.refs)
      if (names_it(text)) return false;
  }
  return true;
}

}  // namespace

// Two behaviours may not drive the same body part at once: the one already scheduled keeps it, unless
// the newcomer is <required>, in which case the old one is stopped. A newcomer that is free to move
// (see movable()) waits for the part instead, up to RealizerOptions::max_retime.
void Realizer::resolve_body_conflicts(Scheduled& b) {
  double gnow = global_seconds(clock_.now());
  std::vector<PlannedBehaviour> kept;
  bool changed = false;
  for (std::size_t i = 0; i < b.plan.behaviours.size(); ++i) {
    PlannedBehaviour mine = b.plan.behaviours[i];
    const bool can_move = !mine.spec->required && movable(b.plan, mine);
    double moved = 0;
    bool drop = false;
    // Each pass finds the first conflict; a moved behaviour is checked again from its new place.
    for (int pass = 0; pass < 8 && !drop; ++pass) {
      double my_start = global_seconds(b.at(mine.start())), my_end = global_seconds(b.at(mine.end()));
      std::optional<std::pair<std::string, double>> busy;  // who, until when
      std::string part;
      for (auto& other : blocks_) {
        if (!other->active() || other->held || other.get() == &b || busy || interrupts(b, other->plan.id())) continue;
        for (std::size_t j = 0; j < other->plan.behaviours.size() && !busy; ++j) {
          if (other->interrupted[j]) continue;
          const PlannedBehaviour& theirs = other->plan.behaviours[j];
          double their_start = global_seconds(other->at(theirs.start())), their_end = global_seconds(other->at(theirs.end()));
          if (std::max(my_start, their_start) >= std::min(my_end, their_end) - kOverlapTolerance) continue;
          auto shared = std::find_first_of(mine.body_parts.begin(), mine.body_parts.end(), theirs.body_parts.begin(), theirs.body_parts.end());
          if (shared == mine.body_parts.end()) continue;
          std::string who = other->plan.id() + ":" + theirs.id();
          if (mine.spec->required) {
            stop_behaviour(*other, j);
            emit(other.get(), warning_feedback(other->plan.id(), {who, std::string(warning::kImpossibleToSchedule),
                                                                   who + " stopped: required " + b.plan.id() + ":" + mine.id() + " needs the " + *shared, {}},
                                               gnow, other->character));
            continue;
          }
          busy = std::pair{who, their_end};
          part = *shared;
        }
      }
      if (!busy) break;
      double delay = busy->second - my_start;
      const std::string me = b.plan.id() + ":" + mine.id();
      if (can_move && moved + delay <= options_.max_retime + kOverlapTolerance) {
        moved += delay;
        for (PlannedSync& sync : mine.syncs) sync.time += delay;
        emit(&b, warning_feedback(b.plan.id(), {me, std::string(warning::kImpossibleToSchedule),
                                                me + " retimed: the " + part + " is busy with " + busy->first + " until " +
                                                    format_seconds(busy->second) + " s; it starts " + format_seconds(moved) + " s later", {}},
                                  gnow, b.character));
        changed = true;
        continue;
      }
      drop = true;
      emit(&b, warning_feedback(b.plan.id(), {me, std::string(warning::kImpossibleToSchedule),
                                              me + " dropped: the " + part + " is busy with " + busy->first + " until " +
                                                  format_seconds(busy->second) + " s", {}},
                                gnow, b.character));
    }
    if (drop) changed = true;
    else kept.push_back(std::move(mine));
  }
  if (!changed) return;
  b.plan.behaviours = std::move(kept);
  b.plan.duration = 0;
  for (const PlannedBehaviour& pb : b.plan.behaviours) b.plan.duration = std::max(b.plan.duration, pb.end());
  b.interrupted.assign(b.plan.behaviours.size(), 0);
}

void Realizer::end_now(Scheduled& b, const std::string& why) {
  if (!b.active()) return;
  TimePoint now = clock_.now();
  if (b.started) {
    emit(&b, block_progress(b.plan.id(), false, global_seconds(now), b.character));
  } else {
    emit(&b, warning_feedback(b.plan.id(), {b.plan.id(), std::string(warning::kImpossibleToSchedule),
                                            "block " + b.plan.id() + " removed before it started: " + why, {}},
                              global_seconds(now), b.character));
  }
  b.state = BlockState::Done;
  b.ended = now;
}

void Realizer::set_paused(Scheduled& b, bool user, const std::string& suspended_by) {
  if (!b.active()) return;
  bool was = b.paused();
  if (user) b.user_paused = true;
  if (!suspended_by.empty()) b.suspended_by = suspended_by;
  if (!was && b.paused()) {
    b.paused_since = clock_.now();
    b.state = BlockState::Paused;
  }
}

void Realizer::set_unpaused(Scheduled& b, bool user, const std::string& suspended_by) {
  if (!b.active() || !b.paused()) return;
  if (user) b.user_paused = false;
  if (!suspended_by.empty() && b.suspended_by == suspended_by) b.suspended_by.clear();
  if (b.paused()) return;
  TimePoint now = clock_.now();
  // A pending block whose start had not come yet keeps its start, unless the pause went past it.
  if (b.started) b.start += now - b.paused_since;
  else if (b.start < now) b.start = now;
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

// Where a chunk hands over to the next: when the last of its behaviours begins to retract (its relax
// point; speech and behaviours without one, their end).
double Realizer::chunk_point(const Scheduled& b) const {
  double point = 0;
  for (std::size_t i = 0; i < b.plan.behaviours.size(); ++i) {
    if (b.interrupted[i]) continue;
    const PlannedBehaviour& pb = b.plan.behaviours[i];
    const PlannedSync* relax = pb.type() == BehaviourType::Speech ? nullptr : pb.find("relax");
    point = std::max(point, relax ? relax->time : pb.end());
  }
  return std::min(point, b.end_local);
}

// A chunk that starts takes over the body parts its predecessors are still retracting.
void Realizer::take_over_from_chunks(Scheduled& b) {
  double gnow = global_seconds(clock_.now());
  for (const std::string& id : b.after) {
    Scheduled* before = find_active(id);
    if (!before || before == &b) continue;
    const double now_local = to_seconds(clock_.now() - before->start);
    for (std::size_t j = 0; j < before->plan.behaviours.size(); ++j) {
      const PlannedBehaviour& theirs = before->plan.behaviours[j];
      if (before->interrupted[j] || theirs.end() <= now_local + kOverlapTolerance) continue;  // already over
      for (const PlannedBehaviour& mine : b.plan.behaviours) {
        auto shared = std::find_first_of(theirs.body_parts.begin(), theirs.body_parts.end(), mine.body_parts.begin(), mine.body_parts.end());
        if (shared == theirs.body_parts.end()) continue;
        stop_behaviour(*before, j);
        std::string who = before->plan.id() + ":" + theirs.id();
        emit(before, warning_feedback(before->plan.id(), {who, std::string(warning::kImpossibleToSchedule),
                                                          who + " retraction cut: chunk " + b.plan.id() + ":" + mine.id() + " takes the " + *shared, {}},
                                      gnow, before->character));
        break;
      }
    }
  }
}

void Realizer::predict(Scheduled& b) {
  b.predicted = true;
  emit(&b, prediction_feedback(b.plan, global_seconds(b.start), global_seconds(clock_.now()), b.character));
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

int Realizer::add_observer(FeedbackObserver observer) {
  std::lock_guard lock(mutex_);
  observers_.emplace(next_observer_, std::move(observer));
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
  std::vector<FeedbackObserver> observers;
  {
    std::lock_guard lock(mutex_);
    feedback.swap(pending_);
    for (auto& [handle, observer] : observers_) observers.push_back(observer);
  }
  for (const Feedback& f : feedback)
    for (const FeedbackObserver& o : observers) o(f);
}

}  // namespace dubravka::realizer
