#pragma once
// The planner's solver (plan_block): sync points are nodes, references and <synchronize> equalities
// over them, <before>/<after> inequalities. planner_relations.cpp turns the block's references into
// relations; planner.cpp places behaviours from them. Private to realizer/src.
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "dubravka/realizer/planner.hpp"
#include "union_find.hpp"

namespace dubravka::realizer::planning {

inline constexpr double kTolerance = 1e-6;  // seconds: far below the 1 ms the tests demand
inline constexpr int kBlockStart = 0;       // node 0 is the block's start, time 0
inline constexpr int kAnchored = -1;        // group of behaviours tied to the block start
inline constexpr double kMaxSeconds = 1e7;  // ~115 days: keeps clock arithmetic far from overflow

std::string seconds(double t);  // "%.3f", for messages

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
  BlockPlanner(PlannedBlock& out, const SpeechTiming& speech, const PlannerOptions& options);
  void run();

 private:
  // ---- references -> relations (once) ----

  int node(int behaviour, int point) const { return first_node_[behaviour] + point; }
  int behaviour_of(int n) const { return n == kBlockStart ? -1 : node_owner_[n - 1].first; }
  std::string describe(int n) const;

  // The node a reference names, or nullopt with a warning. `owner` is whose reference it is.
  std::optional<std::pair<int, double>> resolve(const std::string& text, int owner, SourcePos pos, const std::string& context);

  // A broken reference is ignored (the behaviour is placed without it), unless the behaviour is required.
  void reference_problem(int owner, const std::string& who, std::string_view type, SourcePos pos, const std::string& text);
  void collect_relations();

  // ---- one planning attempt with the current set of dropped behaviours/constraints ----

  bool active(int n) const { return n == kBlockStart || !dropped_[behaviour_of(n)]; }
  std::optional<Conflict> attempt();
  std::optional<Conflict> blame(const Equality& e, const std::string& reason) const;
  bool is_known(int n) const { return known_[uf_->find(n).first]; }
  double known_time(int n) const;
  void set_time(int n, double t);

  // Places behaviour b from its known points, stretching its model between them.
  std::optional<Conflict> place(int b, int group);
  double time_of(int n) const { return n == kBlockStart ? 0 : time_[n]; }
  int group_of(int n) const { return n == kBlockStart ? kAnchored : group_[behaviour_of(n)]; }
  double group_min(int g) const;
  void shift_group(int g, double delta);

  // <before>/<after>: move a floating group later (or earlier, if it stays inside the block).
  std::optional<Conflict> enforce_order();

  // ---- results ----

  void finish();
  void fail(const std::string& reason);
  void warn(const std::string& id, std::string_view type, SourcePos pos, const std::string& text);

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
}  // namespace dubravka::realizer::planning
