// Template elements: AIML 1.0.1's star, srai, set/get, think, condition, random, bot, plus the
// extensions d:set, d:goto, d:timer, d:cancel, d:resume and d:bml.
#include <charconv>
#include <sstream>

#include "parser_context.hpp"
#include "text_util.hpp"

namespace dubravka::dialogue {
namespace {

// AIML 1.0.1 elements this engine knows but does not implement: named, so authors know why.
bool is_unsupported_aiml(const std::string& n) {
  static const char* names[] = {"person", "person2", "gender", "date", "id", "size", "version", "system",
                                "javascript", "gossip", "learn", "that", "input", "formal", "sentence"};
  for (auto* x : names) {
    if (n == x) return true;
  }
  return false;
}

int index_attribute(const pugi::xml_node& node, ParserContext& ctx) {
  auto a = node.attribute("index");
  if (!a) return 1;
  std::string s = a.value();
  int v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || v < 1) {
    ctx.error(node, "index='" + s + "' must be a whole number from 1");
    return 1;
  }
  return v;
}

Node node_at(NodeKind kind, const pugi::xml_node& el, ParserContext& ctx) {
  Node n;
  n.kind = kind;
  n.where = ctx.position(el);
  return n;
}

std::string required(const pugi::xml_node& node, const char* attr, ParserContext& ctx) {
  auto a = node.attribute(attr);
  if (!a || std::string(a.value()).empty()) {
    ctx.error(node, std::string("<") + node.name() + "> needs a " + attr + "=\"...\" attribute");
    return {};
  }
  return a.value();
}

std::optional<Condition> ext_condition(const pugi::xml_node& node, ParserContext& ctx) {
  auto a = ctx.ext_attribute(node, "if");
  if (!a) return std::nullopt;
  auto parsed = parse_condition(a.value());
  if (!parsed.condition) {
    ctx.error(node, "bad condition: " + parsed.error);
    return std::nullopt;
  }
  return parsed.condition;
}

std::vector<Branch> parse_branches(const pugi::xml_node& node, bool random, ParserContext& ctx) {
  std::vector<Branch> out;
  bool seen_default = false;
  for (auto child : node.children()) {
    if (child.type() == pugi::node_pcdata && squeeze_spaces(child.value()).empty()) continue;
    if (child.type() == pugi::node_comment) continue;
    auto q = ctx.name_of(child);
    if (child.type() != pugi::node_element || q.space != Space::Aiml || q.local != "li") {
      ctx.error(child.type() == pugi::node_element ? child : node,
                std::string("<") + node.name() + "> may only hold <li> elements");
      continue;
    }
    Branch b;
    if (!random) {
      if (auto n = child.attribute("name")) b.name = n.value();
      if (auto v = child.attribute("value")) b.value = to_upper(squeeze_spaces(v.value()));
      b.test = ext_condition(child, ctx);
      bool is_default = !b.value && !b.test;
      if (seen_default) ctx.error(child, "the default <li> (no value) must be the last one");
      if (is_default) seen_default = true;
    }
    b.body = parse_template_body(child, ctx);
    out.push_back(std::move(b));
  }
  if (out.empty()) ctx.error(node, std::string("<") + node.name() + "> needs at least one <li>");
  return out;
}

Node parse_condition_element(const pugi::xml_node& el, ParserContext& ctx) {
  Node n = node_at(NodeKind::Condition, el, ctx);
  auto name = el.attribute("name");
  auto value = el.attribute("value");
  if (value || ctx.ext_attribute(el, "if")) {
    // Block form: the body is output when the predicate matches.
    if (value && !name) ctx.error(el, "<condition value=...> needs name=\"...\" too");
    Branch b;
    if (name) b.name = name.value();
    if (value) b.value = to_upper(squeeze_spaces(value.value()));
    b.test = ext_condition(el, ctx);
    b.body = parse_template_body(el, ctx);
    n.branches.push_back(std::move(b));
    return n;
  }
  if (name) n.condition_name = name.value();
  n.branches = parse_branches(el, false, ctx);
  for (auto& b : n.branches) {
    if (!b.name && n.condition_name.empty() && b.value) {
      ctx.problem(Severity::Error, b.body.empty() ? n.where : b.body.front().where,
                  "<li value=...> inside a <condition> without name=... needs its own name=\"...\"");
    }
  }
  return n;
}

Node parse_effect(const pugi::xml_node& el, ParserContext& ctx) {
  Node n = node_at(NodeKind::Effect, el, ctx);
  n.text = required(el, "var", ctx);
  auto value = el.attribute("value");
  auto add = el.attribute("add");
  if (value && add) ctx.error(el, "<d:set> takes value=... or add=..., not both");
  if (add) {
    std::string s = add.value();
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), n.add);
    if (ec != std::errc() || p != s.data() + s.size()) ctx.error(el, "add='" + s + "' must be a whole number");
    n.has_add = true;
  } else if (value) {
    n.value = value.value();
  } else {
    n.children = parse_template_body(el, ctx);  // the value is computed, e.g. <star/>
  }
  return n;
}

Node parse_timer(const pugi::xml_node& el, ParserContext& ctx) {
  Node n = node_at(NodeKind::StartTimer, el, ctx);
  n.text = required(el, "name", ctx);
  std::string after = required(el, "after", ctx);
  std::istringstream in(after);
  double seconds = -1;
  std::string unit;
  in >> seconds >> unit;
  if (!after.empty() && (!in.eof() && !in) ) seconds = -1;
  if (unit == "ms") seconds /= 1000;
  else if (!unit.empty() && unit != "s") seconds = -1;
  if (!after.empty() && !(seconds > 0 && seconds < 86400)) {
    ctx.error(el, "after='" + after + "' must be a time such as 20s or 500ms, more than 0 and under a day");
  }
  n.seconds = seconds;
  // from="now": it runs from when the template is chosen, not from the end of what the template says.
  if (auto from = el.attribute("from")) {
    n.value = from.value();
    if (n.value != "now" && n.value != "end") ctx.error(el, "from='" + n.value + "' must be now or end");
  }
  return n;
}

Node parse_extension(const pugi::xml_node& el, const QName& q, ParserContext& ctx) {
  Node n;
  n.where = ctx.position(el);
  if (q.local == "set") return parse_effect(el, ctx);
  if (q.local == "timer") return parse_timer(el, ctx);
  if (q.local == "goto") {
    n.kind = NodeKind::Goto;
    n.text = required(el, "state", ctx);
  } else if (q.local == "cancel") {
    n.kind = NodeKind::CancelTimer;
    n.text = required(el, "name", ctx);
  } else if (q.local == "resume") {
    n.kind = NodeKind::Resume;
  } else if (q.local == "repeat") {
    n.kind = NodeKind::Repeat;
  } else if (q.local == "bml") {
    ctx.error(el, "<d:bml> must be a direct child of <template>");
    n.kind = NodeKind::Text;
  } else {
    ctx.error(el, "unknown element <" + std::string(el.name()) + "> in the Dubravka namespace");
    n.kind = NodeKind::Text;
  }
  return n;
}

Node parse_aiml_element(const pugi::xml_node& el, const QName& q, ParserContext& ctx) {
  Node n;
  n.where = ctx.position(el);
  const auto& l = q.local;
  if (l == "star" || l == "thatstar" || l == "topicstar") {
    n.kind = l == "star" ? NodeKind::Star : (l == "thatstar" ? NodeKind::ThatStar : NodeKind::TopicStar);
    n.index = index_attribute(el, ctx);
  } else if (l == "srai" || l == "think" || l == "uppercase" || l == "lowercase") {
    n.kind = l == "srai" ? NodeKind::Srai : l == "think" ? NodeKind::Think
             : l == "uppercase" ? NodeKind::Uppercase : NodeKind::Lowercase;
    n.children = parse_template_body(el, ctx);
  } else if (l == "sr") {
    n.kind = NodeKind::Sr;
  } else if (l == "set") {
    n.kind = NodeKind::Set;
    n.text = required(el, "name", ctx);
    n.children = parse_template_body(el, ctx);
  } else if (l == "get" || l == "bot") {
    n.kind = l == "get" ? NodeKind::Get : NodeKind::Bot;
    n.text = required(el, "name", ctx);
  } else if (l == "condition") {
    return parse_condition_element(el, ctx);
  } else if (l == "random") {
    n.kind = NodeKind::Random;
    n.branches = parse_branches(el, true, ctx);
  } else if (is_unsupported_aiml(l)) {
    ctx.error(el, "<" + l + "> is AIML 1.0.1 but this engine does not support it");
    n.kind = NodeKind::Text;
  } else {
    ctx.error(el, "unknown element <" + std::string(el.name()) + "> in a template");
    n.kind = NodeKind::Text;
  }
  return n;
}

// Serialises d:bml's children as they are written, for the BML builder to insert.
std::string inner_xml(const pugi::xml_node& el) {
  std::ostringstream out;
  for (auto child : el.children()) child.print(out, "", pugi::format_raw);
  return out.str();
}

}  // namespace

std::vector<Node> parse_template_body(const pugi::xml_node& parent, ParserContext& ctx) {
  std::vector<Node> out;
  struct DepthGuard {
    int& depth;
    ~DepthGuard() { --depth; }
  } guard{++ctx.depth};
  if (ctx.depth > ParserContext::kMaxDepth) {
    if (ctx.depth == ParserContext::kMaxDepth + 1) {
      ctx.error(parent, "template elements nested more than " + std::to_string(ParserContext::kMaxDepth) + " deep");
    }
    return out;
  }
  for (auto child : parent.children()) {
    switch (child.type()) {
      case pugi::node_pcdata:
      case pugi::node_cdata: {
        Node n;
        n.kind = NodeKind::Text;
        n.text = child.value();
        n.where = ctx.position(child);
        out.push_back(std::move(n));
        break;
      }
      case pugi::node_element: {
        auto q = ctx.name_of(child);
        if (q.space == Space::Extension && q.local == "bml" && ctx.name_of(parent).local == "template") break;
        if (q.space == Space::Aiml) out.push_back(parse_aiml_element(child, q, ctx));
        else if (q.space == Space::Extension) out.push_back(parse_extension(child, q, ctx));
        else ctx.error(child, "unknown element <" + std::string(child.name()) + "> (its namespace is not declared)");
        break;
      }
      default:
        break;  // comments, processing instructions
    }
  }
  return out;
}

Template parse_template(const pugi::xml_node& node, ParserContext& ctx) {
  Template t;
  t.where = ctx.position(node);
  t.condition = ext_condition(node, ctx);
  t.conditional = static_cast<bool>(ctx.ext_attribute(node, "if"));
  if (auto to = ctx.ext_attribute(node, "to")) {
    t.addressee = to.value();
    static const char* allowed[] = {"left", "right", "both", "speaker", "other", "present", "event"};
    bool ok = false;
    for (auto* a : allowed) ok = ok || t.addressee == a;
    if (!ok) ctx.error(node, "d:to='" + t.addressee + "' must be left, right, both, speaker, other, present or event");
  }
  if (auto p = ctx.ext_attribute(node, "priority")) {
    std::string v = p.value();
    if (v == "normal") t.priority = BmlPriority::Normal;
    else if (v == "merge") t.priority = BmlPriority::Merge;
    else if (v == "interrupt") t.priority = BmlPriority::Interrupt;
    else ctx.error(node, "d:priority='" + v + "' must be normal, merge or interrupt");
  }
  if (auto r = ctx.ext_attribute(node, "resumable")) {
    std::string v = r.value();
    if (v == "true" || v == "false") t.resumable = v == "true";
    else ctx.error(node, "d:resumable='" + v + "' must be true or false");
  }
  for (auto a : node.attributes()) {
    std::string n = a.name();
    if (n.rfind("xmlns", 0) == 0) continue;
    if (!ctx.is_ext_attribute(a)) {
      ctx.error(node, "unknown attribute " + n + " on <template>");
    } else {
      auto local = n.substr(n.find(':') + 1);
      if (local != "if" && local != "to" && local != "priority" && local != "resumable") ctx.error(node, "unknown attribute " + n + " on <template>");
    }
  }
  int bml_blocks = 0;
  for (auto child : node.children()) {
    auto q = ctx.name_of(child);
    if (child.type() == pugi::node_element && q.space == Space::Extension && q.local == "bml") {
      if (++bml_blocks > 1) ctx.error(child, "a template may hold one <d:bml> only");
      t.author_bml = inner_xml(child);
    }
  }
  t.body = parse_template_body(node, ctx);
  return t;
}

std::vector<std::string> parse_pattern_words(const pugi::xml_node& node, ParserContext& ctx,
                                             const std::map<std::string, std::string>& bot) {
  std::string text;
  for (auto child : node.children()) {
    if (child.type() == pugi::node_pcdata || child.type() == pugi::node_cdata) {
      text += child.value();
    } else if (child.type() == pugi::node_element) {
      auto q = ctx.name_of(child);
      if (q.space == Space::Aiml && q.local == "bot") {
        auto it = bot.find(child.attribute("name").value());
        if (it == bot.end()) ctx.error(child, std::string("no bot property '") + child.attribute("name").value() + "'");
        else text += " " + it->second + " ";
      } else {
        ctx.error(child, std::string("<") + child.name() + "> is not allowed in <" + node.name() + ">");
      }
    }
  }
  std::vector<std::string> words;
  for (auto& w : split_words(text)) {
    if (w == "*" || w == "_") {
      words.push_back(w);
      continue;
    }
    for (auto& n : normalise_input(w)) words.push_back(n);
    if (normalise_input(w).size() != 1 || to_upper(w) != normalise_input(w).front()) {
      ctx.warning(node, "pattern word '" + w + "' is not normalised (write it in capitals, without punctuation)");
    }
  }
  return words;
}

}  // namespace dubravka::dialogue
