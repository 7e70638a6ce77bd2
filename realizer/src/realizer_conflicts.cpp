// Body parts between blocks: a merging block's behaviours against those already scheduled, and a
// chunk taking over the parts its predecessor is still retracting (inside one block: block_conflicts.cpp).
#include <algorithm>

#include "dubravka/realizer/feedback.hpp"
#include "dubravka/realizer/sync_ref.hpp"
#include "scheduled.hpp"

namespace dubravka::realizer {

using detail::kOverlapTolerance;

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

}  // namespace dubravka::realizer
