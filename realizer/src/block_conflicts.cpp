// Body-part conflicts inside one block (BML 1.0: the realizer resolves them and reports each one).
#include <algorithm>
#include <numeric>

#include "dubravka/realizer/feedback.hpp"
#include "dubravka/realizer/planner.hpp"

namespace dubravka::realizer {
namespace {

constexpr double kTouching = 0.001;  // behaviours that merely touch do not conflict (as between blocks)

// What the motion engine mixes as one layer. Different kinds that share a part are layered, not
// fought over: a nod or head shift rides on the gaze's head turn, a gaze's torso turn on the posture.
enum class Kind { None, Gaze, Head, Gesture, Face, Body, Speech };

// Kinds whose later behaviour the motion engine merges with the earlier one where they overlap: the later
// gaze takes the eyes over from its start, head movements add up, the later gesture of a hand blends over
// the earlier one by its envelope, the same action unit blends. One voice, one walk and one stance
// cannot: there the later behaviour is dropped.
bool merges(Kind k) { return k == Kind::Gaze || k == Kind::Head || k == Kind::Gesture || k == Kind::Face; }

Kind kind_of(BehaviourType type) {
  switch (type) {
    case BehaviourType::Gaze:
    case BehaviourType::GazeShift: return Kind::Gaze;
    case BehaviourType::Head:
    case BehaviourType::HeadDirectionShift: return Kind::Head;
    case BehaviourType::Gesture:
    case BehaviourType::Pointing: return Kind::Gesture;
    case BehaviourType::Face:
    case BehaviourType::FaceLexeme:
    case BehaviourType::FaceFacs:
    case BehaviourType::FaceShift: return Kind::Face;
    case BehaviourType::Posture:
    case BehaviourType::PostureShift:
    case BehaviourType::Locomotion: return Kind::Body;
    case BehaviourType::Speech: return Kind::Speech;
    default: return Kind::None;
  }
}

// The part both need while both run, or "" when they can run together.
std::string contested_part(const PlannedBehaviour& a, const PlannedBehaviour& b) {
  if (kind_of(a.type()) == Kind::None || kind_of(a.type()) != kind_of(b.type())) return {};
  if (std::max(a.start(), b.start()) >= std::min(a.end(), b.end()) - kTouching) return {};
  auto shared = std::find_first_of(a.body_parts.begin(), a.body_parts.end(), b.body_parts.begin(), b.body_parts.end());
  return shared == a.body_parts.end() ? std::string() : *shared;
}

std::string span(const PlannedBehaviour& b) { return format_seconds(b.start()) + " .. " + format_seconds(b.end()) + " s"; }

}  // namespace

void resolve_block_conflicts(PlannedBlock& plan) {
  if (plan.failed || plan.behaviours.size() < 2) return;
  const std::string& block = plan.id();
  // The later behaviour is the one that starts later; at the same start, the one written later.
  std::vector<std::size_t> order(plan.behaviours.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return plan.behaviours[x].start() < plan.behaviours[y].start(); });
  std::vector<char> dropped(plan.behaviours.size(), 0);
  std::vector<std::size_t> kept;  // in start order
  for (std::size_t later : order) {
    const PlannedBehaviour& mine = plan.behaviours[later];
    bool keep = true;
    for (std::size_t k = 0; k < kept.size() && keep;) {
      const PlannedBehaviour& theirs = plan.behaviours[kept[k]];
      std::string part = contested_part(theirs, mine);
      if (part.empty()) {
        ++k;
        continue;
      }
      const std::string me = block + ":" + mine.id(), them = block + ":" + theirs.id();
      if (merges(kind_of(mine.type()))) {
        plan.warnings.push_back({me, std::string(warning::kImpossibleToSchedule),
                                 me + " merged with " + them + " (" + span(theirs) + "), which has the " + part +
                                     " in the same block: the later one takes over where they overlap",
                                 mine.spec->pos});
        break;  // one warning: it keeps its timing, and so does the earlier one
      }
      if (mine.spec->required && theirs.spec->required) {
        std::string why = "required " + theirs.id() + " (" + span(theirs) + ") and " + mine.id() + " (" + span(mine) + ") both need the " + part;
        plan.warnings.push_back({block, std::string(warning::kImpossibleToSchedule), "block " + block + " fails: " + why, plan.source.pos});
        plan.failed = true;
        plan.failure = why;
        plan.behaviours.clear();
        plan.duration = 0;
        return;
      }
      if (mine.spec->required) {  // the required one keeps the part: the earlier one goes
        plan.warnings.push_back({them, std::string(warning::kImpossibleToSchedule),
                                 them + " dropped: required " + me + " needs the " + part + " at " + format_seconds(mine.start()) + " s (same block)",
                                 theirs.spec->pos});
        dropped[kept[k]] = 1;
        kept.erase(kept.begin() + static_cast<std::ptrdiff_t>(k));
        continue;
      }
      plan.warnings.push_back({me, std::string(warning::kImpossibleToSchedule),
                               me + " dropped: " + them + " (" + span(theirs) + ") has the " + part + " in the same block; the later of the two gives way",
                               mine.spec->pos});
      keep = false;
    }
    if (keep) kept.push_back(later);
    else dropped[later] = 1;
  }
  if (std::find(dropped.begin(), dropped.end(), 1) == dropped.end()) return;
  std::vector<PlannedBehaviour> remaining;
  plan.duration = 0;
  for (std::size_t i = 0; i < plan.behaviours.size(); ++i) {
    if (dropped[i]) continue;
    plan.duration = std::max(plan.duration, plan.behaviours[i].end());
    remaining.push_back(std::move(plan.behaviours[i]));
  }
  plan.behaviours = std::move(remaining);
}

}  // namespace dubravka::realizer
