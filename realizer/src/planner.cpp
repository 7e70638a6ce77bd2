#include "dubravka/realizer/planner.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <set>
#include <unordered_map>

#include "dubravka/realizer/sync_ref.hpp"
#include "union_find.hpp"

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

namespace {

constexpr double kTolerance = 1e-6;  // seconds: far below the 1 ms the tests demand
constexpr int kBlockStart = 0;       // node 0 is the block's start, time 0
constexpr int kAnchored = -1;        // group of behaviours tied to the block start
constexpr double kMaxSeconds = 1e7;  // ~115 days: keeps clock arithmetic far from overflow

std::string seconds(double t) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f", t);
  return buffer;
}

// t(a) = t(b) + d, from a sync attribute (owner = its behaviour) or a <synchronize> (constraint).
struct Equality {
  int a, b;
  double d;
  int owner;       // behaviour to blame on a contradiction (-1: none)
  int constraint;  // -1: a sync attribute
};

// t(lo) + lo_offset <= t(hi) + hi_offset, from <before>/<after>.
struct Inequality {
  int lo;
  double lo_offset;
  int hi;
  double hi_offset;
  int constraint;
};

struct Conflict {
  int behaviour = -1;
  int constraint = -1;
  std::string reason;
};

class BlockPlanner {
 public:
  BlockPlanner(PlannedBlock& out, const SpeechTiming& speech, const PlannerOptions& options)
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

  void run() {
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

 private:
  // ---- references -> relations (once) ----

  int node(int behaviour, int point) const { return first_node_[behaviour] + point; }
  int behaviour_of(int n) const { return n == kBlockStart ? -1 : node_owner_[n - 1].first; }

  std::string describe(int n) const {
    if (n == kBlockStart) return block_.id + ":start";
    auto [b, p] = node_owner_[n - 1];
    return block_.behaviours[b].id + ":" + models_[b].points[p].name;
  }

  // The node a reference names, or nullopt with a warning. `owner` is whose reference it is.
  std::optional<std::pair<int, double>> resolve(const std::string& text, int owner, SourcePos pos, const std::string& context) {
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
  void reference_problem(int owner, const std::string& who, std::string_view type, SourcePos pos, const std::string& text) {
    if (owner >= 0 && block_.behaviours[owner].required) {
      fail("required behaviour " + block_.behaviours[owner].id + ": " + text);
      return;
    }
    warn(who, type, pos, text + " (reference ignored)");
  }

  void collect_relations() {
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

  // ---- one planning attempt with the current set of dropped behaviours/constraints ----

  bool active(int n) const { return n == kBlockStart || !dropped_[behaviour_of(n)]; }

  std::optional<Conflict> attempt() {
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

  std::optional<Conflict> blame(const Equality& e, const std::string& reason) const {
    Conflict c{e.owner, -1, reason};
    bool owner_required = e.owner >= 0 && block_.behaviours[e.owner].required;
    if (e.constraint >= 0 && (e.owner < 0 || owner_required) && !block_.constraints[e.constraint].required)
      c = {-1, e.constraint, reason};
    return c;
  }

  bool is_known(int n) const { return known_[uf_->find(n).first]; }
  double known_time(int n) const {
    auto [root, offset] = uf_->find(n);
    return root_value_[root] + offset;
  }
  void set_time(int n, double t) {
    auto [root, offset] = uf_->find(n);
    if (!known_[root])
      for (int b : root_members_[root]) ++known_points_[b];
    known_[root] = 1;
    root_value_[root] = t - offset;
  }

  // Places behaviour b from its known points, stretching its model between them.
  std::optional<Conflict> place(int b, int group) {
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

  double time_of(int n) const { return n == kBlockStart ? 0 : time_[n]; }
  int group_of(int n) const { return n == kBlockStart ? kAnchored : group_[behaviour_of(n)]; }

  double group_min(int g) const {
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

  void shift_group(int g, double delta) {
    for (std::size_t b = 0; b < models_.size(); ++b) {
      if (dropped_[b] || group_[b] != g) continue;
      for (std::size_t p = 0; p < models_[b].points.size(); ++p) time_[node(static_cast<int>(b), static_cast<int>(p))] += delta;
    }
  }

  // <before>/<after>: move a floating group later (or earlier, if it stays inside the block).
  std::optional<Conflict> enforce_order() {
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

  // ---- results ----

  void finish() {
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

  void fail(const std::string& reason) {
    if (out_.failed) return;
    out_.failed = true;
    out_.failure = reason;
    out_.behaviours.clear();
    warn(block_.id, warning::kImpossibleToSchedule, block_.pos, "block " + block_.id + " fails: " + reason);
  }

  void warn(const std::string& id, std::string_view type, SourcePos pos, const std::string& text) {
    Warning w{id, std::string(type), text, pos};
    if (std::find(out_.warnings.begin(), out_.warnings.end(), w) == out_.warnings.end()) out_.warnings.push_back(std::move(w));
  }

  PlannedBlock& out_;
  const BlockSpec& block_;
  const ExternalSyncLookup& external_;
  std::vector<BehaviourModel> models_;
  std::vector<std::vector<int>> orders_;  // point indices sorted by default offset
  std::vector<int> first_node_;
  std::vector<std::pair<int, int>> node_owner_;  // node-1 -> (behaviour, point)
  std::unordered_map<std::string, int> index_of_;
  int node_count_ = 1;
  std::vector<Equality> equalities_;
  std::vector<Inequality> inequalities_;
  std::vector<char> dropped_, dropped_constraint_;

  const UnionFind* uf_ = nullptr;
  std::vector<char> known_;          // per union-find root
  std::vector<double> root_value_;   // per root: t(node) = root_value_[root] + offset(node)
  std::vector<std::vector<int>> root_members_;  // per root: the behaviour of each of its nodes
  std::vector<int> known_points_;               // per behaviour: how many of its points are known
  std::vector<double> time_;         // per node, once its behaviour is placed
  std::vector<int> group_;
  std::vector<char> resolved_;
};

}  // namespace

PlannedBlock plan_block(BlockSpec block, const SpeechTiming& speech, const PlannerOptions& options) {
  PlannedBlock out;
  out.source = std::move(block);
  out.warnings = out.source.warnings;
  BlockPlanner planner(out, speech, options);
  planner.run();
  resolve_block_conflicts(out);
  return out;
}

}  // namespace dubravka::realizer
