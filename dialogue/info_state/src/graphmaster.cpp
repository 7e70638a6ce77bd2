#include "graphmaster.hpp"

#include <set>

namespace dubravka::dialogue {

// Segment markers cannot occur in normalised input (it has no '<'), so they never clash with words.
namespace {
const std::string kThatMark = "<THAT>";
const std::string kTopicMark = "<TOPIC>";
bool is_mark(const std::string& t) { return t == kThatMark || t == kTopicMark; }
}  // namespace

struct Graphmaster::Node {
  std::map<std::string, std::unique_ptr<Node>, std::less<>> words;
  std::unique_ptr<Node> underscore, star;
  std::vector<std::size_t> categories;  // ending here, in file order
};

Graphmaster::Graphmaster() : root_(std::make_unique<Node>()) {}
Graphmaster::~Graphmaster() = default;
Graphmaster::Graphmaster(Graphmaster&&) noexcept = default;
Graphmaster& Graphmaster::operator=(Graphmaster&&) noexcept = default;

void Graphmaster::add(const Category& c, std::size_t index) {
  Node* node = root_.get();
  auto step = [&](const std::string& token) {
    std::unique_ptr<Node>* slot = nullptr;
    if (token == "_") slot = &node->underscore;
    else if (token == "*") slot = &node->star;
    else slot = &node->words[token];
    if (!*slot) *slot = std::make_unique<Node>();
    node = slot->get();
  };
  for (auto& t : c.pattern) step(t);
  step(kThatMark);
  for (auto& t : c.that) step(t);
  step(kTopicMark);
  for (auto& t : c.topic) step(t);
  node->categories.push_back(index);
}

namespace {

struct Search {
  const std::vector<std::string>& tokens;
  const Graphmaster::Accept& accept;
  std::vector<std::pair<int, std::string>> captures;  // (segment, words)
  // (node, position) pairs already searched in vain: whether a node's categories are accepted does
  // not depend on the captures, so a second visit would fail again. Keeps the search polynomial.
  std::set<std::pair<const Graphmaster::Node*, std::size_t>> failed;

  int segment_at(std::size_t pos) const {
    int s = 0;
    for (std::size_t i = 0; i < pos; ++i) s += is_mark(tokens[i]) ? 1 : 0;
    return s;
  }

  bool offer(const Graphmaster::Node& node) {
    if (node.categories.empty()) return false;
    Captures out;
    for (auto& [segment, words] : captures) {
      (segment == 0 ? out.stars : segment == 1 ? out.thatstars : out.topicstars).push_back(words);
    }
    for (auto index : node.categories) {
      if (accept(index, out)) return true;
    }
    return false;
  }

  bool wildcard(const Graphmaster::Node& child, std::size_t pos) {
    int segment = segment_at(pos);
    std::string words;
    for (std::size_t end = pos + 1; end <= tokens.size() && !is_mark(tokens[end - 1]); ++end) {
      if (!words.empty()) words += ' ';
      words += tokens[end - 1];
      captures.emplace_back(segment, words);
      bool found = walk(child, end);
      captures.pop_back();
      if (found) return true;
    }
    return false;
  }

  bool walk(const Graphmaster::Node& node, std::size_t pos) {
    if (failed.count({&node, pos})) return false;
    bool found = explore(node, pos);
    if (!found) failed.insert({&node, pos});
    return found;
  }

  bool explore(const Graphmaster::Node& node, std::size_t pos) {
    if (pos == tokens.size()) return offer(node);
    if (node.underscore && wildcard(*node.underscore, pos)) return true;
    auto it = node.words.find(tokens[pos]);
    if (it != node.words.end() && walk(*it->second, pos + 1)) return true;
    return node.star && wildcard(*node.star, pos);
  }
};

}  // namespace

bool Graphmaster::search(const std::vector<std::string>& input, const std::vector<std::string>& that,
                         const std::vector<std::string>& topic, const Accept& accept) const {
  if (input.empty()) return false;
  static const std::vector<std::string> nothing = {"UNDEFINED"};
  std::vector<std::string> tokens = input;
  tokens.push_back(kThatMark);
  for (auto& t : that.empty() ? nothing : that) tokens.push_back(t);
  tokens.push_back(kTopicMark);
  for (auto& t : topic.empty() ? nothing : topic) tokens.push_back(t);
  Search s{tokens, accept, {}, {}};
  return s.walk(*root_, 0);
}

}  // namespace dubravka::dialogue
