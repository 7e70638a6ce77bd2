#pragma once
// The AIML Graphmaster: a word trie over the path "PATTERN <THAT> THAT <TOPIC> TOPIC", searched
// depth first with "_" before the exact word before "*", each wildcard taking the fewest words first.
// The first complete path found wins; when its categories have no valid template the search goes on.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pattern.hpp"

namespace dubravka::dialogue {

class Graphmaster {
 public:
  Graphmaster();
  ~Graphmaster();
  Graphmaster(Graphmaster&&) noexcept;
  Graphmaster& operator=(Graphmaster&&) noexcept;

  void add(const Category& category, std::size_t index);

  // Offers each matching category (by index), in search order, until `accept` returns true.
  // Returns whether one was accepted.
  using Accept = std::function<bool(std::size_t index, const Captures& captures)>;
  bool search(const std::vector<std::string>& input, const std::vector<std::string>& that,
              const std::vector<std::string>& topic, const Accept& accept) const;

  struct Node;

 private:
  std::unique_ptr<Node> root_;
};

}  // namespace dubravka::dialogue
