#pragma once
// Union-find whose members carry offsets: after unite(a, b, d), t(a) - t(b) == d is known for every
// pair in one set. A contradictory unite (a cycle with a non-zero total) is refused.
#include <cmath>
#include <utility>
#include <vector>

namespace dubravka::realizer {

class UnionFind {
 public:
  explicit UnionFind(int n) : parent_(static_cast<std::size_t>(n)), offset_(static_cast<std::size_t>(n), 0.0) {
    for (int i = 0; i < n; ++i) parent_[static_cast<std::size_t>(i)] = i;
  }

  // (root, t(i) - t(root)), compressing the path on the way.
  std::pair<int, double> find(int i) const {
    int root = i;
    double total = 0;
    while (parent_[root] != root) {
      total += offset_[root];
      root = parent_[root];
    }
    // Second pass: point every node on the path straight at the root.
    double remaining = total;
    while (parent_[i] != i) {
      int next = parent_[i];
      double own = offset_[i];
      parent_[i] = root;
      offset_[i] = remaining;
      remaining -= own;
      i = next;
    }
    return {root, total};
  }

  // Requires t(a) = t(b) + d. False when a and b are already related differently.
  bool unite(int a, int b, double d, double tolerance = 1e-6) {
    auto [ra, oa] = find(a);
    auto [rb, ob] = find(b);
    if (ra == rb) return std::abs((oa - ob) - d) <= tolerance;
    // t(ra) = t(a) - oa = t(b) + d - oa = t(rb) + ob + d - oa
    parent_[ra] = rb;
    offset_[ra] = ob + d - oa;
    return true;
  }

  // t(a) - t(b) for two members of one set.
  double relative(int a, int b) const { return find(a).second - find(b).second; }

 private:
  mutable std::vector<int> parent_;
  mutable std::vector<double> offset_;
};

}  // namespace dubravka::realizer
