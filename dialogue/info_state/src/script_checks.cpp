#include "script_checks.hpp"

#include <functional>
#include <map>
#include <set>

#include "builtin_variables.hpp"
#include "graphmaster.hpp"
#include "pattern.hpp"
#include "text_util.hpp"

namespace dubravka::dialogue {
namespace {

std::size_t wildcards(const std::vector<std::string>& words) {
  std::size_t n = 0;
  for (auto& w : words) n += is_wildcard(w) ? 1 : 0;
  return n;
}

// Text of a node list when it holds nothing but text (so an srai's target is known before running).
std::optional<std::string> constant_text(const std::vector<Node>& nodes) {
  std::string out;
  for (auto& n : nodes) {
    if (n.kind != NodeKind::Text) return std::nullopt;
    out += n.text;
  }
  return out;
}

class Checker {
 public:
  Checker(const Script& s, std::vector<ScriptProblem>& problems) : s_(s), problems_(problems) {}

  void run() {
    collect_aiml_sets();
    for (auto& c : s_.categories) check_category(c);
    check_states();
    check_timers();
    check_shadowing();
    check_srai_loops();
  }

 private:
  void report(Severity sev, Position where, std::string reason) {
    problems_.push_back({sev, Diagnostic{s_.file, where.line, where.column, std::move(reason)}});
  }

  void walk(const std::vector<Node>& nodes, const std::function<void(const Node&)>& visit) {
    for (auto& n : nodes) {
      visit(n);
      walk(n.children, visit);
      for (auto& b : n.branches) walk(b.body, visit);
    }
  }

  void collect_aiml_sets() {
    for (auto& c : s_.categories) {
      for (auto& t : c.templates) {
        walk(t.body, [&](const Node& n) {
          if (n.kind == NodeKind::Set) aiml_set_.insert(n.text);
        });
      }
    }
  }

  const VariableDecl* declared(const std::string& name) const {
    auto it = s_.variables.find(name);
    return it == s_.variables.end() ? nullptr : &it->second;
  }

  void check_condition(const Condition& cond, Position where) {
    for (auto& cmp : cond.all) {
      auto* v = declared(cmp.variable);
      if (!v) {
        if (!aiml_set_.count(cmp.variable)) report(Severity::Error, where, "undefined variable '" + cmp.variable + "' in d:if");
        continue;
      }
      bool ordering = cmp.op != CompareOp::Equal && cmp.op != CompareOp::NotEqual;
      if (ordering && v->type != VarType::Int) {
        report(Severity::Error, where, "'" + cmp.variable + "' is not an int, so it cannot be compared with < or >");
      }
      if (cmp.value != "*" && !fits_type(v->type, cmp.value)) {
        report(Severity::Error, where, "'" + cmp.value + "' can never be a value of '" + cmp.variable + "'");
      }
    }
  }

  void check_category(const Category& c) {
    for (std::size_t k = 0; k < c.templates.size(); ++k) {
      auto& t = c.templates[k];
      if (t.condition) check_condition(*t.condition, t.where);
      if (!t.conditional && k + 1 < c.templates.size()) {
        report(Severity::Warning, c.templates[k + 1].where,
               "this template is never chosen: the one before it has no d:if and always holds");
      }
      walk(t.body, [&](const Node& n) { check_node(c, n); });
    }
  }

  void check_node(const Category& c, const Node& n) {
    switch (n.kind) {
      case NodeKind::Get:
      case NodeKind::Set:
        if (n.kind == NodeKind::Get && !declared(n.text) && !aiml_set_.count(n.text)) {
          report(Severity::Warning, n.where, "variable '" + n.text + "' is read but never declared or set");
        }
        if (n.kind == NodeKind::Set && declared(n.text) && declared(n.text)->builtin && n.text != "topic") {
          report(Severity::Error, n.where, "'" + n.text + "' is kept by the engine and cannot be set");
        }
        break;
      case NodeKind::Condition:
        if (!n.condition_name.empty() && !declared(n.condition_name) && !aiml_set_.count(n.condition_name)) {
          report(Severity::Warning, n.where, "condition on '" + n.condition_name + "', which is never declared or set");
        }
        for (auto& b : n.branches) {
          if (b.name && !declared(*b.name) && !aiml_set_.count(*b.name)) {
            report(Severity::Warning, n.where, "condition on '" + *b.name + "', which is never declared or set");
          }
          if (b.test) check_condition(*b.test, n.where);
        }
        break;
      case NodeKind::Effect: {
        auto* v = declared(n.text);
        if (!v) {
          report(Severity::Error, n.where, "undefined variable '" + n.text + "' (declare it with <d:variable>)");
        } else if (v->builtin) {
          report(Severity::Error, n.where, "'" + n.text + "' is kept by the engine and cannot be set");
        } else if (n.has_add && v->type != VarType::Int) {
          report(Severity::Error, n.where, "add=... needs an int variable; '" + n.text + "' is not one");
        } else if (!n.has_add && n.children.empty() && !fits_type(v->type, n.value)) {
          report(Severity::Error, n.where, "'" + n.value + "' is not a valid value for '" + n.text + "'");
        }
        break;
      }
      case NodeKind::Goto:
        if (!n.text.empty() && !s_.find_state(n.text)) report(Severity::Error, n.where, "no state named '" + n.text + "'");
        goto_targets_.insert(n.text);
        break;
      case NodeKind::StartTimer:
        started_timers_.insert(n.text);
        break;
      case NodeKind::Star:
        if (c.trigger != EventKind::Speech || static_cast<std::size_t>(n.index) > wildcards(c.pattern)) {
          report(Severity::Error, n.where, "<star index=\"" + std::to_string(n.index) + "\"/> but the pattern has " +
                                               std::to_string(c.trigger == EventKind::Speech ? wildcards(c.pattern) : 0) +
                                               " wildcards");
        }
        break;
      case NodeKind::ThatStar:
        if (static_cast<std::size_t>(n.index) > wildcards(c.that)) {
          report(Severity::Error, n.where, "<thatstar/> beyond the wildcards of <that>");
        }
        break;
      case NodeKind::TopicStar:
        if (static_cast<std::size_t>(n.index) > wildcards(c.topic)) {
          report(Severity::Error, n.where, "<topicstar/> beyond the wildcards of the topic");
        }
        break;
      case NodeKind::Sr:
        if (c.trigger != EventKind::Speech || wildcards(c.pattern) == 0) {
          report(Severity::Error, n.where, "<sr/> needs a wildcard in the pattern");
        }
        break;
      default:
        break;
    }
  }

  void check_states() {
    for (auto& st : s_.states) {
      if (st.name != s_.initial_state && !goto_targets_.count(st.name)) {
        report(Severity::Warning, st.where, "state '" + st.name + "' is unreachable: it is not initial and no d:goto leads to it");
      }
    }
  }

  void check_timers() {
    std::set<std::string> handled;
    for (auto& c : s_.categories) {
      if (c.trigger != EventKind::Timer) continue;
      handled.insert(c.event_value);
      if (!started_timers_.count(c.event_value)) {
        report(Severity::Warning, c.where, "timer '" + c.event_value + "' is never started");
      }
    }
    for (auto& c : s_.categories) {
      for (auto& t : c.templates) {
        walk(t.body, [&](const Node& n) {
          if (n.kind == NodeKind::StartTimer && !handled.count(n.text)) {
            report(Severity::Warning, n.where, "timer '" + n.text + "' has no <d:event on=\"timer\"> category");
          }
        });
      }
    }
  }

  static std::string key(const Category& c) {
    return std::to_string(static_cast<int>(c.trigger)) + "|" + join_words(c.pattern) + "|" + join_words(c.that) + "|" +
           join_words(c.topic) + "|" + c.event_value;
  }

  static bool always_answers(const Category& c) {
    for (auto& t : c.templates) {
      if (!t.conditional) return true;
    }
    return false;
  }

  void check_scope_shadowing(const std::vector<std::size_t>& indices) {
    std::map<std::string, const Category*> first_total;
    for (auto i : indices) {
      auto& c = s_.categories[i];
      auto k = key(c);
      auto it = first_total.find(k);
      if (it != first_total.end()) {
        report(Severity::Warning, c.where,
               "this category is never chosen: the one at line " + std::to_string(it->second->where.line) +
                   " has the same trigger and always answers");
      } else if (always_answers(c)) {
        first_total[k] = &c;
      }
    }
  }

  void check_shadowing() {
    check_scope_shadowing(s_.global_categories);
    for (auto& st : s_.states) check_scope_shadowing(st.categories);
  }

  // The category an srai with fixed text reaches from `from`'s scope, among those without a that or
  // topic guard (the guards depend on the run). Uses the same Graphmaster search as the engine.
  const Category* srai_target(const Category& from, const std::string& text) {
    auto input = normalise_input(text);
    const Category* found = nullptr;
    auto take = [&](std::size_t i, const Captures&) {
      found = &s_.categories[i];
      return true;
    };
    auto it = tries_.find(from.state);
    if (it != tries_.end() && it->second.search(input, {}, {}, take)) return found;
    tries_.at("").search(input, {}, {}, take);
    return found;
  }

  void build_tries() {
    auto build = [&](const std::string& name, const std::vector<std::size_t>& scope) {
      Graphmaster g;
      for (auto i : scope) {
        if (s_.categories[i].trigger == EventKind::Speech) g.add(s_.categories[i], i);
      }
      tries_.emplace(name, std::move(g));
    };
    build("", s_.global_categories);
    for (auto& st : s_.states) build(st.name, st.categories);
  }

  void check_srai_loops() {
    build_tries();
    std::map<const Category*, std::vector<std::pair<const Category*, Position>>> edges;
    for (auto& c : s_.categories) {
      for (auto& t : c.templates) {
        walk(t.body, [&](const Node& n) {
          if (n.kind != NodeKind::Srai) return;
          auto text = constant_text(n.children);
          if (!text) return;
          if (auto* target = srai_target(c, *text)) edges[&c].push_back({target, n.where});
        });
      }
    }
    // Depth-first search for cycles; each loop is reported once, at the srai that closes it.
    std::map<const Category*, int> colour;  // 0 new, 1 on the stack, 2 done
    std::function<void(const Category*)> visit = [&](const Category* c) {
      colour[c] = 1;
      for (auto& [next, where] : edges[c]) {
        if (colour[next] == 1) {
          report(Severity::Error, where,
                 "srai loop: this srai leads back to the category at line " + std::to_string(next->where.line) +
                     ", which leads here again");
        } else if (colour[next] == 0) {
          visit(next);
        }
      }
      colour[c] = 2;
    };
    for (auto& c : s_.categories) {
      if (colour[&c] == 0) visit(&c);
    }
  }

  const Script& s_;
  std::vector<ScriptProblem>& problems_;
  std::set<std::string> aiml_set_;
  std::set<std::string> goto_targets_;
  std::set<std::string> started_timers_;
  std::map<std::string, Graphmaster> tries_;  // speech categories per scope ("" = GlobalState)
};

}  // namespace

void check_script(const Script& script, std::vector<ScriptProblem>& problems) { Checker(script, problems).run(); }

}  // namespace dubravka::dialogue
