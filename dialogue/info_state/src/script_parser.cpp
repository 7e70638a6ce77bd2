// The document level of a script: <aiml>, <topic>, <category>, d:variable, d:state, d:global, d:bot.
#include <charconv>
#include <fstream>
#include <sstream>

#include "builtin_variables.hpp"
#include "dubravka/dialogue/script.hpp"
#include "parser_context.hpp"
#include "script_checks.hpp"
#include "text_util.hpp"
#include "understanding_parser.hpp"
#include "retrieval.hpp"

namespace dubravka::dialogue {

ParserContext::ParserContext(std::string_view text, std::filesystem::path file, std::vector<ScriptProblem>& problems)
    : lines_(text), file_(std::move(file)), problems_(problems) {}

void ParserContext::read_namespaces(const pugi::xml_node& root) {
  for (auto a : root.attributes()) {
    std::string n = a.name();
    if (n == "xmlns") default_ns_ = a.value();
    else if (n.rfind("xmlns:", 0) == 0) prefixes_.emplace_back(n.substr(6), a.value());
  }
}

namespace {
Space space_of(std::string_view uri) {
  if (uri.empty() || uri == kAimlNamespace) return Space::Aiml;
  if (uri == kExtensionNamespace) return Space::Extension;
  return Space::Other;
}
}  // namespace

QName ParserContext::name_of(const pugi::xml_node& node) const {
  std::string n = node.name();
  auto colon = n.find(':');
  if (colon == std::string::npos) return {space_of(default_ns_), n};
  auto prefix = n.substr(0, colon);
  for (auto& [p, uri] : prefixes_) {
    if (p == prefix) return {space_of(uri), n.substr(colon + 1)};
  }
  return {Space::Other, n.substr(colon + 1)};
}

bool ParserContext::is_ext_attribute(const pugi::xml_attribute& a) const {
  std::string n = a.name();
  auto colon = n.find(':');
  if (colon == std::string::npos) return false;
  auto prefix = n.substr(0, colon);
  for (auto& [p, uri] : prefixes_) {
    if (p == prefix) return uri == kExtensionNamespace;
  }
  return false;
}

pugi::xml_attribute ParserContext::ext_attribute(const pugi::xml_node& node, std::string_view local) const {
  for (auto a : node.attributes()) {
    std::string n = a.name();
    auto colon = n.find(':');
    if (colon != std::string::npos && n.substr(colon + 1) == local && is_ext_attribute(a)) return a;
  }
  return {};
}

Position ParserContext::position(const pugi::xml_node& node) const {
  auto offset = node.offset_debug();
  // For elements pugixml points at the name; step back to the '<' the author sees.
  if (node.type() == pugi::node_element && offset > 0) --offset;
  auto [line, column] = lines_.at(offset);
  return {line, column};
}

void ParserContext::error(const pugi::xml_node& node, std::string reason) {
  problem(Severity::Error, position(node), std::move(reason));
}
void ParserContext::warning(const pugi::xml_node& node, std::string reason) {
  problem(Severity::Warning, position(node), std::move(reason));
}
void ParserContext::problem(Severity severity, Position where, std::string reason) {
  problems_.push_back({severity, Diagnostic{file_, where.line, where.column, std::move(reason)}});
}

const StateDecl* Script::find_state(const std::string& name) const {
  for (auto& s : states) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

std::size_t category_count(const Script& script) { return script.categories.size(); }

namespace {

bool ignorable(const pugi::xml_node& n) {
  return n.type() == pugi::node_comment || n.type() == pugi::node_pi || n.type() == pugi::node_declaration ||
         ((n.type() == pugi::node_pcdata || n.type() == pugi::node_cdata) && squeeze_spaces(n.value()).empty());
}

class DocumentParser {
 public:
  DocumentParser(ParserContext& ctx, Script& script) : ctx_(ctx), s_(script) {}

  void parse_root(const pugi::xml_node& root) {
    ctx_.read_namespaces(root);
    auto q = ctx_.name_of(root);
    if (q.space != Space::Aiml || q.local != "aiml") {
      ctx_.error(root, std::string("the root element must be <aiml>, not <") + root.name() + ">");
      return;
    }
    // Declarations first, so categories anywhere may use any variable or bot property.
    for (auto child : root.children()) {
      auto cq = ctx_.name_of(child);
      if (cq.space == Space::Extension && cq.local == "variable") parse_variable(child);
      if (cq.space == Space::Extension && cq.local == "bot") parse_bot(child);
    }
    for (auto child : root.children()) {
      if (ignorable(child)) continue;
      auto cq = ctx_.name_of(child);
      if (child.type() != pugi::node_element) {
        ctx_.error(child, "text outside a category");
      } else if (cq.space == Space::Aiml && (cq.local == "category" || cq.local == "topic")) {
        parse_group_member(child, "");
      } else if (cq.space == Space::Extension && (cq.local == "variable" || cq.local == "bot")) {
        // read above
      } else if (cq.space == Space::Extension && cq.local == "state") {
        parse_state(child);
      } else if (parse_understanding_top(child, ctx_, s_)) {
        // d:synonyms, d:match
      } else if (cq.space == Space::Extension && cq.local == "global") {
        for (auto g : child.children()) {
          if (!ignorable(g)) parse_group_member(g, "");
        }
      } else {
        ctx_.error(child, "unknown element <" + std::string(child.name()) + "> at the top of the script");
      }
    }
    if (s_.initial_state.empty()) s_.initial_state = s_.states.empty() ? kGlobalStateName : s_.states.front().name;
  }

 private:
  void parse_variable(const pugi::xml_node& el) {
    VariableDecl v;
    v.where = ctx_.position(el);
    v.name = el.attribute("name").value();
    if (v.name.empty()) return ctx_.error(el, "<d:variable> needs name=\"...\"");
    if (is_builtin_variable(v.name)) return ctx_.error(el, "'" + v.name + "' is a built-in variable; pick another name");
    if (s_.variables.count(v.name)) return ctx_.error(el, "variable '" + v.name + "' is declared twice");
    std::string type = el.attribute("type").as_string("string");
    if (type == "int") v.type = VarType::Int;
    else if (type == "bool") v.type = VarType::Bool;
    else if (type != "string") return ctx_.error(el, "type='" + type + "' must be string, int or bool");
    v.initial = el.attribute("default").as_string(v.type == VarType::Int ? "0" : v.type == VarType::Bool ? "false" : "");
    if (!fits_type(v.type, v.initial)) {
      return ctx_.error(el, "default '" + v.initial + "' is not a valid " + type);
    }
    std::string reset = el.attribute("reset").value();
    if (reset == "speech") v.reset_on_speech = true;
    else if (!reset.empty()) ctx_.error(el, "reset='" + reset + "' must be 'speech'");
    s_.variables[v.name] = v;
  }

  void parse_bot(const pugi::xml_node& el) {
    std::string name = el.attribute("name").value();
    if (name.empty()) return ctx_.error(el, "<d:bot> needs name=\"...\"");
    s_.bot[name] = el.attribute("value").value();
  }

  void parse_state(const pugi::xml_node& el) {
    StateDecl st;
    st.where = ctx_.position(el);
    st.name = el.attribute("name").value();
    if (st.name.empty()) return ctx_.error(el, "<d:state> needs name=\"...\"");
    if (st.name == kGlobalStateName) return ctx_.error(el, "use <d:global> for the GlobalState categories");
    if (s_.find_state(st.name)) return ctx_.error(el, "state '" + st.name + "' is declared twice");
    if (el.attribute("initial").as_bool()) {
      if (!s_.initial_state.empty()) ctx_.error(el, "only one state can be initial");
      s_.initial_state = st.name;
    }
    s_.states.push_back(st);
    for (auto child : el.children()) {
      if (!ignorable(child)) parse_group_member(child, st.name);
    }
  }

  // A <category> or a <topic> holding categories, in `state` ("" = global).
  void parse_group_member(const pugi::xml_node& el, const std::string& state) {
    auto q = ctx_.name_of(el);
    if (el.type() == pugi::node_element && q.space == Space::Aiml && q.local == "category") {
      return parse_category(el, state, {"*"});
    }
    if (el.type() == pugi::node_element && q.space == Space::Aiml && q.local == "topic") {
      auto topic = parse_topic_name(el);
      for (auto child : el.children()) {
        if (ignorable(child)) continue;
        auto cq = ctx_.name_of(child);
        if (child.type() == pugi::node_element && cq.space == Space::Aiml && cq.local == "category") {
          parse_category(child, state, topic);
        } else {
          ctx_.error(child.type() == pugi::node_element ? child : el, "<topic> may only hold <category> elements");
        }
      }
      return;
    }
    ctx_.error(el, std::string("expected <category> or <topic>, found ") +
                       (el.type() == pugi::node_element ? "<" + std::string(el.name()) + ">" : "text"));
  }

  std::vector<std::string> parse_topic_name(const pugi::xml_node& el) {
    std::string name = el.attribute("name").value();
    auto words = normalise_input(name);
    if (name.find('*') != std::string::npos || name.find('_') != std::string::npos) {
      words.clear();
      for (auto& w : split_words(name)) {
        if (w == "*" || w == "_") words.push_back(w);
        else for (auto& n : normalise_input(w)) words.push_back(n);
      }
    }
    if (words.empty()) {
      ctx_.error(el, "<topic> needs a non-empty name=\"...\"");
      words = {"*"};
    }
    return words;
  }

  void parse_category(const pugi::xml_node& el, const std::string& state, std::vector<std::string> topic) {
    Category c;
    c.where = ctx_.position(el);
    c.state = state;
    c.topic = std::move(topic);
    c.that = {"*"};
    if (auto a = ctx_.ext_attribute(el, "internal")) c.internal = a.as_bool();
    read_understanding_attributes(el, ctx_, c);
    bool has_trigger = false, has_that = false;
    for (auto child : el.children()) {
      if (ignorable(child)) continue;
      auto q = ctx_.name_of(child);
      if (child.type() != pugi::node_element) {
        ctx_.error(el, "text directly inside <category>");
      } else if (q.space == Space::Aiml && q.local == "pattern") {
        if (has_trigger) ctx_.error(child, "a category has one <pattern> or one <d:event>, not more");
        has_trigger = true;
        c.trigger = EventKind::Speech;
        c.pattern = parse_pattern_words(child, ctx_, s_.bot);
        if (c.pattern.empty()) ctx_.error(child, "empty <pattern>");
      } else if (q.space == Space::Extension && q.local == "event") {
        if (has_trigger) ctx_.error(child, "a category has one <pattern> or one <d:event>, not more");
        has_trigger = true;
        parse_event(child, c);
      } else if (q.space == Space::Aiml && q.local == "that") {
        if (has_that) ctx_.error(child, "a category has at most one <that>");
        has_that = true;
        c.that = parse_pattern_words(child, ctx_, s_.bot);
        if (c.that.empty()) c.that = {"*"};
      } else if (q.space == Space::Aiml && q.local == "template") {
        c.templates.push_back(parse_template(child, ctx_));
      } else if (parse_understanding_child(child, ctx_, c)) {
        // d:example
      } else {
        ctx_.error(child, "unknown element <" + std::string(child.name()) + "> in a category");
      }
    }
    if (!has_trigger) return ctx_.error(el, "the category has neither <pattern> nor <d:event>");
    if (c.templates.empty()) return ctx_.error(el, "the category has no <template>");
    c.order = s_.categories.size();
    auto index = s_.categories.size();
    s_.categories.push_back(std::move(c));
    if (state.empty()) s_.global_categories.push_back(index);
    else s_.states.back().categories.push_back(index);
  }

  void parse_event(const pugi::xml_node& el, Category& c) {
    std::string on = el.attribute("on").value();
    auto kind = event_kind_from(on);
    if (!kind || *kind == EventKind::Speech) {
      ctx_.error(el, "on='" + on + "' must be arrive, leave, attention, unrecognized, collision, observer, timer or finished");
      c.trigger = EventKind::Finished;
      return;
    }
    c.trigger = *kind;
    if (*kind == EventKind::Timer) {
      c.event_value = el.attribute("name").value();
      if (c.event_value.empty()) ctx_.error(el, "<d:event on=\"timer\"> needs name=\"...\"");
    } else if (*kind == EventKind::Attention) {
      c.event_value = el.attribute("value").as_string("away");
      if (c.event_value != "away" && c.event_value != "toward") {
        ctx_.error(el, "value='" + c.event_value + "' must be away or toward");
      }
    }
  }

  ParserContext& ctx_;
  Script& s_;
};

}  // namespace

ScriptLoad parse_script(std::string_view text, const std::filesystem::path& file) {
  ScriptLoad out;
  ParserContext ctx(text, file, out.problems);
  pugi::xml_document doc;
  auto result = doc.load_buffer(text.data(), text.size(), pugi::parse_default | pugi::parse_ws_pcdata);
  if (!result) {
    auto [line, column] = ctx.lines().at(result.offset);
    ctx.problem(Severity::Error, {line, column}, std::string("not well-formed XML: ") + result.description());
    return out;
  }
  auto script = std::make_shared<Script>();
  script->file = file;
  add_builtin_variables(*script);
  DocumentParser parser(ctx, *script);
  auto root = doc.document_element();
  if (!root) {
    ctx.problem(Severity::Error, {1, 1}, "the script is empty");
    return out;
  }
  parser.parse_root(root);
  check_script(*script, out.problems);
  if (!has_errors(out.problems)) check_examples(*script, out.problems);
  std::stable_sort(out.problems.begin(), out.problems.end(), [](const ScriptProblem& a, const ScriptProblem& b) {
    return std::pair(a.where.line, a.where.column) < std::pair(b.where.line, b.where.column);
  });
  out.script = std::move(script);
  return out;
}

ScriptLoad load_script(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    ScriptLoad out;
    out.problems.push_back({Severity::Error, Diagnostic{file, 0, 0, "cannot open the script"}});
    return out;
  }
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_script(buffer.str(), file);
}

std::shared_ptr<const Script> require_usable_script(const std::filesystem::path& file) {
  auto load = load_script(file);
  if (load.usable()) return load.script;
  std::vector<Diagnostic> errors;
  for (auto& p : load.problems) {
    if (p.severity == Severity::Error) errors.push_back(p.where);
  }
  throw InputError(std::move(errors));
}

std::string ScriptProblem::to_string() const {
  Diagnostic d = where;
  d.reason = std::string(severity == Severity::Error ? "error: " : "warning: ") + d.reason;
  return d.to_string();
}

bool has_errors(const std::vector<ScriptProblem>& problems) {
  for (auto& p : problems) {
    if (p.severity == Severity::Error) return true;
  }
  return false;
}

}  // namespace dubravka::dialogue
