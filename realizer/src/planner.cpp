#include "dubravka/realizer/planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <optional>
#include <set>
#include <unordered_map>

#include "block_planner.hpp"
#include "dubravka/realizer/sync_ref.hpp"

namespace dubravka::realizer {

double PlannedBehaviour::start() const { return syncs.empty() ? 0 : syncs.front().time; }
double PlannedBehaviour::end() const {
  double e = start();
  for (const PlannedSync& s : syncs) e = std::max(e, s.time);
  return e;
}
const PlannedSync* PlannedBehaviour::find(std::string_view name) const {
  for (const PlannedSync& s : syncs)
    if (s.name == name) return &s;
  return nullptr;
}

const PlannedBehaviour* PlannedBlock::find(std::string_view behaviour_id) const {
  for (const PlannedBehaviour& b : behaviours)
    if (b.id() == behaviour_id) return &b;
  return nullptr;
}
PlannedBlock::PlannedBlock(const PlannedBlock& other)
    : source(other.source), behaviours(other.behaviours), warnings(other.warnings), failed(other.failed),
      failure(other.failure), duration(other.duration) {
  rebind();
}
PlannedBlock& PlannedBlock::operator=(const PlannedBlock& other) {
  if (this != &other) {
    PlannedBlock copy(other);
    *this = std::move(copy);
  }
  return *this;
}
void PlannedBlock::rebind() {
  for (PlannedBehaviour& b : behaviours) b.spec = &source.behaviours[b.spec_index];
}

namespace planning {

std::string seconds(double t) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f", t);
  return buffer;
}

BlockPlanner::BlockPlanner(PlannedBlock& out, const SpeechTiming& speech, const PlannerOptions& options)
    : out_(out), block_(out.source), external_(options.external) {
  std::size_t n = block_.behaviours.size();
  models_.reserve(n);
  first_node_.reserve(n);
  int next = 1;
  for (std::size_t i = 0; i < n; ++i) {
    const BehaviourSpec& spec = block_.behaviours[i];
    models_.push_back(build_model(spec, speech, options.defaults));
    std::vector<int> order(models_.back().points.size());
    std::iota(order.begin(), order.end(), 0);
    const auto& points = models_.back().points;
    std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return points[x].offset < points[y].offset; });
    orders_.push_back(std::move(order));
    first_node_.push_back(next);
    for (int p = 0; p < static_cast<int>(points.size()); ++p) node_owner_.push_back({static_cast<int>(i), p});
    next += static_cast<int>(points.size());
    index_of_.emplace(spec.id, static_cast<int>(i));
  }
  node_count_ = next;
  dropped_.assign(n, 0);
  dropped_constraint_.assign(block_.constraints.size(), 0);
}

void BlockPlanner::run() {
  collect_relations();
  if (out_.failed) return;
  while (true) {
    std::optional<Conflict> conflict = attempt();
    if (!conflict) break;
    if (conflict->behaviour >= 0) {
      const BehaviourSpec& spec = block_.behaviours[conflict->behaviour];
      if (spec.required) return fail("required behaviour " + spec.id + " cannot be scheduled: " + conflict->reason);
      dropped_[conflict->behaviour] = 1;
      warn(block_.id + ":" + spec.id, warning::kImpossibleToSchedule, spec.pos, spec.id + " dropped: " + conflict->reason);
    } else {
      const ConstraintSpec& c = block_.constraints[conflict->constraint];
      if (c.required) return fail("required constraint cannot be met: " + conflict->reason);
      dropped_constraint_[conflict->constraint] = 1;
      warn(block_.id + (c.id.empty() ? "" : ":" + c.id), warning::kImpossibleToSchedule, c.pos,
           "constraint ignored: " + conflict->reason);
    }
  }
  finish();
}

std::optional<Conflict> BlockPlanner::attempt() {
  UnionFind uf(node_count_);
  for (const Equality& e : equalities_) {
    if (!active(e.a) || !active(e.b) || (e.constraint >= 0 && dropped_constraint_[e.constraint])) continue;
    if (!uf.unite(e.a, e.b, e.d)) {
      std::string reason = describe(e.a) + " cannot be both " + seconds(uf.relative(e.a, e.b)) + " s and " + seconds(e.d) +
                           " s after " + describe(e.b) + " (contradicting references or a cycle)";
      return blame(e, reason);
    }
  }
  known_.assign(node_count_, 0);
  root_value_.assign(node_count_, 0);
  known_points_.assign(models_.size(), 0);
  root_members_.assign(node_count_, {});
  for (int n = 1; n < node_count_; ++n) root_members_[uf.find(n).first].push_back(behaviour_of(n));
  time_.assign(node_count_, 0);
  group_.assign(models_.size(), kAnchored);
  resolved_.assign(models_.size(), 0);
  uf_ = &uf;
  set_time(kBlockStart, 0);

  int current_group = kAnchored;
  int groups = 0;
  while (true) {
    int best = -1, best_score = 0;
    for (std::size_t b = 0; b < models_.size(); ++b) {
      if (dropped_[b] || resolved_[b]) continue;
      int fixed = known_points_[b];
      if (fixed == 0) continue;
      int score = models_[b].rigid ? 1000000 : fixed;
      if (score > best_score) best = static_cast<int>(b), best_score = score;
    }
    if (best < 0) {
      // Nothing left is tied to what is placed: the next behaviour starts a floating group at 0.
      for (std::size_t b = 0; b < models_.size() && best < 0; ++b)
        if (!dropped_[b] && !resolved_[b]) best = static_cast<int>(b);
      if (best < 0) break;
      current_group = groups++;
      set_time(node(best, 0), 0);
    }
    if (auto conflict = place(best, current_group)) return conflict;
  }
  // Floating groups move so that their earliest point is the block start (one pass over all).
  std::vector<double> earliest(static_cast<std::size_t>(groups), 0.0);
  for (std::size_t b = 0; b < models_.size(); ++b) {
    if (dropped_[b] || group_[b] == kAnchored) continue;
    for (std::size_t p = 0; p < models_[b].points.size(); ++p)
      earliest[group_[b]] = std::min(earliest[group_[b]], time_[node(static_cast<int>(b), static_cast<int>(p))]);
  }
  for (std::size_t b = 0; b < models_.size(); ++b) {
    if (dropped_[b] || group_[b] == kAnchored) continue;
    for (std::size_t p = 0; p < models_[b].points.size(); ++p) time_[node(static_cast<int>(b), static_cast<int>(p))] -= earliest[group_[b]];
  }
  return enforce_order();
}

std::optional<Conflict> BlockPlanner::blame(const Equality& e, const std::string& reason) const {
  Conflict c{e.owner, -1, reason};
  bool owner_required = e.owner >= 0 && block_.behaviours[e.owner].required;
  if (e.constraint >= 0 && (e.owner < 0 || owner_required) && !block_.constraints[e.constraint].required)
    c = {-1, e.constraint, reason};
  return c;
}

double BlockPlanner::known_time(int n) const {
  auto [root, offset] = uf_->find(n);
  return root_value_[root] + offset;
}

void BlockPlanner::set_time(int n, double t) {
  auto [root, offset] = uf_->find(n);
  if (!known_[root])
    for (int b : root_members_[root]) ++known_points_[b];
  known_[root] = 1;
  root_value_[root] = t - offset;
}

// Places behaviour b from its known points, stretching its model between them.
std::optional<Conflict> BlockPlanner::place(int b, int group) {
  const BehaviourModel& m = models_[b];
  const std::vector<int>& order = orders_[b];
  const std::string& id = block_.behaviours[b].id;
  std::vector<int> fixed;  // positions in `order` whose time is known
  for (std::size_t k = 0; k < order.size(); ++k)
    if (is_known(node(b, order[k]))) fixed.push_back(static_cast<int>(k));
  for (std::size_t k = 1; k < fixed.size(); ++k) {
    double before = known_time(node(b, order[fixed[k - 1]])), after = known_time(node(b, order[fixed[k]]));
    if (after < before - kTolerance)
      return Conflict{b, -1, id + ":" + m.points[order[fixed[k]]].name + " at " + seconds(after) + " s would come before " + id + ":" +
                                 m.points[order[fixed[k - 1]]].name + " at " + seconds(before) + " s"};
  }
  std::vector<double> t(m.points.size());
  auto off = [&](int k) { return m.points[order[k]].offset; };
  auto at = [&](int k) { return known_time(node(b, order[k])); };
  if (m.rigid) {
    double base = at(fixed[0]) - off(fixed[0]);
    for (int k : fixed) {
      if (std::abs(base + off(k) - at(k)) > kTolerance)
        return Conflict{b, -1, id + " cannot be stretched: " + m.points[order[fixed[0]]].name + " and " + m.points[order[k]].name +
                                   " are fixed " + seconds(at(k) - at(fixed[0])) + " s apart but the speech takes " +
                                   seconds(off(k) - off(fixed[0])) + " s"};
    }
    for (std::size_t k = 0; k < order.size(); ++k) t[order[k]] = base + off(static_cast<int>(k));
  } else {
    std::size_t f = 0;  // next fixed position at or after k
    for (int k = 0; k < static_cast<int>(order.size()); ++k) {
      while (f < fixed.size() && fixed[f] < k) ++f;
      double value;
      if (f < fixed.size() && fixed[f] == k) value = at(k);
      else if (f == 0) value = at(fixed[0]) - (off(fixed[0]) - off(k));
      else if (f == fixed.size()) value = at(fixed.back()) + (off(k) - off(fixed.back()));
      else {
        int lo = fixed[f - 1], hi = fixed[f];
        double span = off(hi) - off(lo);
        value = span > 1e-12 ? at(lo) + (off(k) - off(lo)) * (at(hi) - at(lo)) / span : at(lo);
      }
      t[order[k]] = value;
    }
  }
  for (std::size_t p = 0; p < m.points.size(); ++p) {
    int n = node(b, static_cast<int>(p));
    if (is_known(n)) {
      if (std::abs(known_time(n) - t[p]) > kTolerance)
        return Conflict{b, -1, id + ":" + m.points[p].name + " is tied to another of its own points in a way its timing cannot meet"};
    } else {
      set_time(n, t[p]);
    }
    if (!(std::abs(t[p]) <= kMaxSeconds))  // also catches NaN
      return Conflict{b, -1, id + ":" + m.points[p].name + " would be " + seconds(t[p]) + " s from the block start, beyond any sensible plan"};
    if (group == kAnchored && t[p] < -kTolerance)
      return Conflict{b, -1, id + ":" + m.points[p].name + " would be at " + seconds(t[p]) + " s, before the block starts"};
    time_[n] = t[p];
  }
  resolved_[b] = 1;
  group_[b] = group;
  return std::nullopt;
}

double BlockPlanner::group_min(int g) const {
  double lowest = 0;
  bool any = false;
  for (std::size_t b = 0; b < models_.size(); ++b) {
    if (dropped_[b] || group_[b] != g) continue;
    for (std::size_t p = 0; p < models_[b].points.size(); ++p) {
      double t = time_[node(static_cast<int>(b), static_cast<int>(p))];
      lowest = any ? std::min(lowest, t) : t;
      any = true;
    }
  }
  return lowest;
}

void BlockPlanner::shift_group(int g, double delta) {
  for (std::size_t b = 0; b < models_.size(); ++b) {
    if (dropped_[b] || group_[b] != g) continue;
    for (std::size_t p = 0; p < models_[b].points.size(); ++p) time_[node(static_cast<int>(b), static_cast<int>(p))] += delta;
  }
}

// <before>/<after>: move a floating group later (or earlier, if it stays inside the block).
std::optional<Conflict> BlockPlanner::enforce_order() {
  std::size_t passes = 2 * inequalities_.size() + 2;
  for (std::size_t pass = 0; pass <= passes; ++pass) {
    bool changed = false;
    for (const Inequality& q : inequalities_) {
      if (dropped_constraint_[q.constraint] || !active(q.lo) || !active(q.hi)) continue;
      double lo = time_of(q.lo) + q.lo_offset, hi = time_of(q.hi) + q.hi_offset;
      if (lo <= hi + kTolerance) continue;
      std::string reason = describe(q.lo) + " must not come after " + describe(q.hi) + " (" + seconds(lo) + " s > " + seconds(hi) + " s)";
      if (pass == passes) return Conflict{-1, q.constraint, reason + ", and moving behaviours does not settle it"};
      int g_lo = group_of(q.lo), g_hi = group_of(q.hi);
      double delta = lo - hi;
      if (g_hi != kAnchored && g_hi != g_lo) {
        shift_group(g_hi, delta);
      } else if (g_lo != kAnchored && g_lo != g_hi && group_min(g_lo) - delta >= -kTolerance) {
        shift_group(g_lo, -delta);
      } else {
        return Conflict{-1, q.constraint, reason};
      }
      changed = true;
    }
    if (!changed) break;
  }
  return std::nullopt;
}

void BlockPlanner::finish() {
  for (std::size_t b = 0; b < models_.size(); ++b) {
    if (dropped_[b]) continue;
    PlannedBehaviour planned;
    planned.spec_index = b;
    planned.spec = &block_.behaviours[b];
    planned.body_parts = models_[b].body_parts;
    for (std::size_t p = 0; p < models_[b].points.size(); ++p) {
      const SyncPointModel& point = models_[b].points[p];
      planned.syncs.push_back({point.name, time_[node(static_cast<int>(b), static_cast<int>(p))], point.reported});
    }
    out_.duration = std::max(out_.duration, planned.end());
    out_.behaviours.push_back(std::move(planned));
  }
}

}  // namespace planning

PlannedBlock plan_block(BlockSpec block, const SpeechTiming& speech, const PlannerOptions& options) {
  PlannedBlock out;
  out.source = std::move(block);
  out.warnings = out.source.warnings;
  planning::BlockPlanner planner(out, speech, options);
  planner.run();
  resolve_block_conflicts(out);
  return out;
}

}  // namespace dubravka::realizer
