// The planner's first step: a block's sync attributes and constraints, resolved to relations between
// sync points (a broken reference is reported and ignored, unless its behaviour is required).
#include <algorithm>
#include <string>

#include "block_planner.hpp"
#include "dubravka/realizer/sync_ref.hpp"

namespace dubravka::realizer::planning {

std::string BlockPlanner::describe(int n) const {
  if (n == kBlockStart) return block_.id + ":start";
  auto [b, p] = node_owner_[n - 1];
  return block_.behaviours[b].id + ":" + models_[b].points[p].name;
}

// The node a reference names, or nullopt with a warning. `owner` is whose reference it is.
std::optional<std::pair<int, double>> BlockPlanner::resolve(const std::string& text, int owner, SourcePos pos, const std::string& context) {
  std::string error;
  std::string who = owner >= 0 ? block_.id + ":" + block_.behaviours[owner].id : block_.id;
  std::optional<SyncRef> ref = parse_sync_ref(text, &error);
  if (!ref) {
    reference_problem(owner, who, warning::kParsingFailure, pos, context + ": " + error);
    return std::nullopt;
  }
  if (!ref->block.empty() && ref->block != block_.id) {
    std::string why = "no other block can be referred to here";
    std::optional<double> at = external_ ? external_(*ref, why) : std::nullopt;
    if (!at) {
      reference_problem(owner, who, warning::kNoSuchTarget, pos, context + ": '" + text + "' points into block " + ref->block + ": " + why);
      return std::nullopt;
    }
    return std::pair{kBlockStart, *at + ref->offset};
  }
  if (ref->absolute()) return std::pair{kBlockStart, ref->offset};
  auto it = index_of_.find(ref->behaviour);
  if (it == index_of_.end()) {
    reference_problem(owner, who, warning::kNoSuchTarget, pos, context + ": no behaviour '" + ref->behaviour + "' in block " + block_.id);
    return std::nullopt;
  }
  int point = models_[it->second].find(ref->sync);
  if (point < 0) {
    reference_problem(owner, who, warning::kNoSuchTarget, pos,
                      context + ": " + ref->behaviour + " has no sync point '" + ref->sync + "'");
    return std::nullopt;
  }
  return std::pair{node(it->second, point), ref->offset};
}

// A broken reference is ignored (the behaviour is placed without it), unless the behaviour is required.
void BlockPlanner::reference_problem(int owner, const std::string& who, std::string_view type, SourcePos pos, const std::string& text) {
  if (owner >= 0 && block_.behaviours[owner].required) {
    fail("required behaviour " + block_.behaviours[owner].id + ": " + text);
    return;
  }
  warn(who, type, pos, text + " (reference ignored)");
}

void BlockPlanner::collect_relations() {
  for (std::size_t i = 0; i < block_.behaviours.size() && !out_.failed; ++i) {
    const BehaviourSpec& spec = block_.behaviours[i];
    int b = static_cast<int>(i);
    for (const auto& [name, text] : spec.syncs) {
      int point = models_[b].find(name);
      if (point < 0) {
        warn(block_.id + ":" + spec.id, warning::kParsingFailure, spec.pos, spec.id + " has no sync point '" + name + "': ignored");
        continue;
      }
      if (auto target = resolve(text, b, spec.pos, spec.id + "." + name + "=\"" + text + "\""))
        equalities_.push_back({node(b, point), target->first, target->second, b, -1});
    }
  }
  for (std::size_t ci = 0; ci < block_.constraints.size() && !out_.failed; ++ci) {
    const ConstraintSpec& c = block_.constraints[ci];
    int cidx = static_cast<int>(ci);
    std::vector<std::pair<int, double>> points;
    for (const std::string& text : c.refs) {
      auto target = resolve(text, -1, c.pos, "constraint sync ref=\"" + text + "\"");
      if (out_.failed) return;
      if (!target) {
        if (c.required) return fail("required constraint refers to '" + text + "', which does not exist");
        continue;
      }
      points.push_back(*target);
    }
    if (c.kind == ConstraintKind::Synchronize) {
      // Every point coincides with the first (offsets included): t(p) + o_p = t(first) + o_first.
      for (std::size_t k = 1; k < points.size(); ++k) {
        int owner = behaviour_of(points[k].first);
        if (owner < 0) owner = behaviour_of(points[0].first);
        equalities_.push_back({points[k].first, points[0].first, points[0].second - points[k].second, owner, cidx});
      }
      continue;
    }
    auto reference = resolve(c.ref, -1, c.pos, std::string(c.kind == ConstraintKind::Before ? "before" : "after") + " ref=\"" + c.ref + "\"");
    if (out_.failed) return;
    if (!reference) {
      if (c.required) return fail("required constraint refers to '" + c.ref + "', which does not exist");
      continue;
    }
    for (const auto& p : points) {
      if (c.kind == ConstraintKind::Before)  // every sync happens before the reference
        inequalities_.push_back({p.first, p.second, reference->first, reference->second, cidx});
      else  // every sync happens after the reference
        inequalities_.push_back({reference->first, reference->second, p.first, p.second, cidx});
    }
  }
}

void BlockPlanner::fail(const std::string& reason) {
  if (out_.failed) return;
  out_.failed = true;
  out_.failure = reason;
  out_.behaviours.clear();
  warn(block_.id, warning::kImpossibleToSchedule, block_.pos, "block " + block_.id + " fails: " + reason);
}

void BlockPlanner::warn(const std::string& id, std::string_view type, SourcePos pos, const std::string& text) {
  Warning w{id, std::string(type), text, pos};
  if (std::find(out_.warnings.begin(), out_.warnings.end(), w) == out_.warnings.end()) out_.warnings.push_back(std::move(w));
}

}  // namespace dubravka::realizer::planning
