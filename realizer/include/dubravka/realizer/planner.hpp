#pragma once
// Resolves every sync point of every behaviour in a block to a time (seconds from block start).
//
// References and <synchronize> are equalities, solved with a weighted union-find over sync points;
// each behaviour is then placed from the points that are fixed (anchored to the block start first,
// speech first because it cannot stretch), stretching its duration model piecewise-linearly between
// fixed points. Behaviours tied to nothing absolute float as a group, shifted so that none starts
// before the block. <before>/<after> move floating groups when they are violated. A behaviour whose
// timing is contradictory (cycles, reversed points, speech squeezed, before block start) is dropped
// with a warning, unless it is <required>: then the whole block fails.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "dubravka/realizer/behaviour_model.hpp"
#include "dubravka/realizer/bml_document.hpp"
#include "dubravka/realizer/speech_timing.hpp"
#include "dubravka/realizer/sync_ref.hpp"

namespace dubravka::realizer {

struct PlannedSync {
  std::string name;
  double time = 0;  // seconds from block start
  bool reported = true;
};

struct PlannedBehaviour {
  const BehaviourSpec* spec = nullptr;  // points into PlannedBlock::source
  std::size_t spec_index = 0;           // its index in PlannedBlock::source.behaviours
  std::vector<PlannedSync> syncs;       // canonical order (reported ones are in time order)
  std::vector<std::string> body_parts;

  const std::string& id() const { return spec->id; }
  BehaviourType type() const { return spec->type; }
  double start() const;
  double end() const;
  const PlannedSync* find(std::string_view name) const;
};

struct PlannedBlock {
  BlockSpec source;
  std::vector<PlannedBehaviour> behaviours;  // declaration order, dropped ones left out
  std::vector<Warning> warnings;             // the parser's and the planner's
  bool failed = false;                       // a required behaviour or constraint cannot be met
  std::string failure;
  double duration = 0;                       // latest end of a behaviour (0 for an empty block)

  const std::string& id() const { return source.id; }
  const PlannedBehaviour* find(std::string_view behaviour_id) const;

  PlannedBlock() = default;
  PlannedBlock(const PlannedBlock& other);
  PlannedBlock& operator=(const PlannedBlock& other);
  PlannedBlock(PlannedBlock&&) noexcept = default;
  PlannedBlock& operator=(PlannedBlock&&) noexcept = default;

 private:
  void rebind();  // re-points spec after a copy
};

// Where a sync point of another, already scheduled block falls, in seconds after the start of the block
// being planned (before the reference's own offset is added); nullopt with `why` filled in when that
// block, behaviour or point is unknown or its timing is not fixed. Core BML 1.0 only synchronises inside a
// block; the realizer offers this for blocks that merge in while the referenced one runs.
using ExternalSyncLookup = std::function<std::optional<double>(const SyncRef& ref, std::string& why)>;

struct PlannerOptions {
  ModelDefaults defaults;
  ExternalSyncLookup external;  // empty: references into other blocks are reported and ignored
};

// Plans the block, then resolves its body-part conflicts (resolve_block_conflicts).
PlannedBlock plan_block(BlockSpec block, const SpeechTiming& speech, const PlannerOptions& options = {});

// Two behaviours of one block of the same kind (gaze, head, gesture, face, posture and locomotion, speech)
// that need the same body part at the same time give one IMPOSSIBLE_TO_SCHEDULE warning naming both, and
// the later one (later start; at the same start, written later) gives way: a gaze, head movement,
// gesture or facial action is merged (both keep their timing; the motion engine lets the later one take
// over where they overlap), a speech, locomotion or posture is dropped. A <required> later one that
// would be dropped takes the part instead and the earlier one is dropped; two required ones fail the
// block. Behaviours of different kinds that share a part are layered by the motion engine (a nod on a
// gaze's head turn) and are no conflict.
void resolve_block_conflicts(PlannedBlock& plan);

}  // namespace dubravka::realizer
