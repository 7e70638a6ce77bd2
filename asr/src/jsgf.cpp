// The forms of a parsed JSGF grammar: its words, closed and bounded forms, and its text.
#include "dubravka/asr/jsgf.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <functional>
#include <map>
#include <sstream>

#include "dubravka/core/diagnostic.hpp"

#include "jsgf_util.hpp"

namespace dubravka::asr {
namespace {

using Kind = JsgfExpansion::Kind;
using jsgf_detail::collect_refs;
using jsgf_detail::lower;

void split_words(const std::string& token, std::set<std::string>& out) {
  std::istringstream in(token);
  std::string w;
  while (in >> w) out.insert(lower(w));
}

void collect_words(const JsgfGrammar& g, const JsgfExpansion& e, std::set<std::string>& out, std::set<std::string>& seen) {
  if (e.kind == Kind::Token) split_words(e.text, out);
  if (e.kind == Kind::RuleRef && seen.insert(e.text).second) {
    if (auto* r = g.find(e.text)) collect_words(g, r->body, out, seen);
  }
  for (auto& c : e.children) collect_words(g, c, out, seen);
}

bool reaches_repetition(const JsgfGrammar& g, const JsgfExpansion& e, std::set<std::string>& seen) {
  if (e.kind == Kind::Plus || e.kind == Kind::Star) return true;
  if (e.kind == Kind::RuleRef && seen.insert(e.text).second) {
    if (auto* r = g.find(e.text); r && reaches_repetition(g, r->body, seen)) return true;
  }
  for (auto& c : e.children)
    if (reaches_repetition(g, c, seen)) return true;
  return false;
}

JsgfExpansion make(Kind k) {
  JsgfExpansion e;
  e.kind = k;
  return e;
}

// The closed form of an expansion; `rule_kind` says which referenced rules became Void or Null.
JsgfExpansion close_expansion(const JsgfExpansion& e, const std::map<std::string, Kind>& rule_kind) {
  switch (e.kind) {
    case Kind::Token:
    case Kind::Null:
    case Kind::Void: return e;
    case Kind::RuleRef: {
      auto it = rule_kind.find(e.text);
      if (it != rule_kind.end() && (it->second == Kind::Void || it->second == Kind::Null)) return make(it->second);
      return e;
    }
    case Kind::Plus: return make(Kind::Void);
    case Kind::Star: return make(Kind::Null);
    case Kind::Optional: {
      JsgfExpansion c = close_expansion(e.children.front(), rule_kind);
      if (c.kind == Kind::Void || c.kind == Kind::Null) return make(Kind::Null);
      JsgfExpansion o = e;
      o.children = {std::move(c)};
      return o;
    }
    case Kind::Sequence: {
      JsgfExpansion s = e;
      s.children.clear();
      for (auto& c : e.children) {
        JsgfExpansion x = close_expansion(c, rule_kind);
        if (x.kind == Kind::Void) return make(Kind::Void);
        if (x.kind != Kind::Null) s.children.push_back(std::move(x));
      }
      if (s.children.empty()) return make(Kind::Null);
      if (s.children.size() == 1) return std::move(s.children.front());
      return s;
    }
    case Kind::Alternatives: {
      JsgfExpansion a = e;
      a.children.clear();
      a.weights.clear();
      for (std::size_t i = 0; i < e.children.size(); ++i) {
        JsgfExpansion x = close_expansion(e.children[i], rule_kind);
        if (x.kind == Kind::Void) continue;
        a.children.push_back(std::move(x));
        if (!e.weights.empty()) a.weights.push_back(e.weights[i]);
      }
      if (a.children.empty()) return make(Kind::Void);
      if (a.children.size() == 1 && a.weights.empty()) return std::move(a.children.front());
      return a;
    }
  }
  return e;
}

JsgfExpansion bound_expansion(const JsgfExpansion& e) {
  JsgfExpansion b = e;
  for (auto& c : b.children) c = bound_expansion(c);
  if (e.kind == Kind::Plus || e.kind == Kind::Star) {
    const JsgfExpansion& x = b.children.front();
    JsgfExpansion opt = make(Kind::Optional);
    opt.children = {x};
    JsgfExpansion seq = make(Kind::Sequence);
    seq.children = {x, opt};
    if (e.kind == Kind::Plus) return seq;
    JsgfExpansion outer = make(Kind::Optional);
    outer.children = {seq};
    return outer;
  }
  return b;
}

void print(const JsgfExpansion& e, std::string& out, bool in_sequence) {
  switch (e.kind) {
    case Kind::Token: {
      std::istringstream in(e.text);
      std::string w;
      bool first = true;
      while (in >> w) {
        if (!first) out += ' ';
        out += lower(w);
        first = false;
      }
      return;
    }
    case Kind::RuleRef: out += "<" + e.text + ">"; return;
    case Kind::Null: out += "<NULL>"; return;
    case Kind::Void: out += "<VOID>"; return;
    case Kind::Optional:
      out += "[ ";
      print(e.children.front(), out, false);
      out += " ]";
      return;
    case Kind::Plus:
    case Kind::Star: {
      const auto& c = e.children.front();
      const bool simple = c.kind == Kind::RuleRef || (c.kind == Kind::Token && c.text.find(' ') == std::string::npos);
      if (simple) {
        print(c, out, true);
      } else {
        out += "( ";
        print(c, out, false);
        out += " )";
      }
      out += e.kind == Kind::Plus ? "+" : "*";
      return;
    }
    case Kind::Sequence:
      for (std::size_t i = 0; i < e.children.size(); ++i) {
        if (i) out += ' ';
        print(e.children[i], out, true);
      }
      return;
    case Kind::Alternatives:
      if (in_sequence) out += "( ";
      for (std::size_t i = 0; i < e.children.size(); ++i) {
        if (i) out += " | ";
        if (!e.weights.empty()) {
          std::ostringstream w;
          w << e.weights[i];
          out += "/" + w.str() + "/ ";
        }
        print(e.children[i], out, false);
      }
      if (in_sequence) out += " )";
      return;
  }
}

}  // namespace

const JsgfRule* JsgfGrammar::find(std::string_view rule) const {
  for (auto& r : rules)
    if (r.name == rule) return &r;
  // A qualified reference <grammar.rule> to this grammar.
  if (!name.empty() && rule.size() > name.size() + 1 && rule.substr(0, name.size()) == name && rule[name.size()] == '.') {
    const auto local = rule.substr(name.size() + 1);
    for (auto& r : rules)
      if (r.name == local) return &r;
  }
  return nullptr;
}

std::set<std::string> JsgfGrammar::words() const {
  std::set<std::string> out, seen;
  for (auto& r : rules)
    if (r.is_public) collect_words(*this, r.body, out, seen);
  return out;
}

bool JsgfGrammar::has_repetition() const {
  std::set<std::string> seen;
  for (auto& r : rules)
    if (r.is_public && reaches_repetition(*this, r.body, seen)) return true;
  return false;
}

std::optional<JsgfGrammar> JsgfGrammar::closed() const {
  // Rules in dependency order (no recursion: parse_jsgf refuses it).
  std::map<std::string, Kind> rule_kind;
  std::map<std::string, JsgfExpansion> bodies;
  std::function<void(const JsgfRule&)> visit = [&](const JsgfRule& r) {
    if (bodies.count(r.name)) return;
    std::vector<const JsgfExpansion*> refs;
    collect_refs(r.body, refs);
    for (auto* ref : refs)
      if (auto* d = find(ref->text); d && d != &r) visit(*d);
    JsgfExpansion b = close_expansion(r.body, rule_kind);
    rule_kind[r.name] = b.kind;
    bodies[r.name] = std::move(b);
  };
  for (auto& r : rules) visit(r);
  JsgfGrammar out;
  out.name = name;
  bool any_public = false;
  for (auto& r : rules) {
    JsgfRule c = r;
    c.body = bodies[r.name];
    if (c.body.kind == Kind::Void) {
      if (r.is_public) continue;  // nothing of it is left
      continue;                   // references to it were replaced already
    }
    any_public = any_public || c.is_public;
    out.rules.push_back(std::move(c));
  }
  if (!any_public) return std::nullopt;
  return out;
}

JsgfGrammar JsgfGrammar::bounded() const {
  JsgfGrammar out = *this;
  for (auto& r : out.rules) r.body = bound_expansion(r.body);
  return out;
}

std::string JsgfGrammar::to_text() const {
  // Only what a public rule reaches.
  std::set<std::string> reachable;
  std::function<void(const JsgfExpansion&)> mark = [&](const JsgfExpansion& e) {
    if (e.kind == Kind::RuleRef) {
      if (auto* r = find(e.text); r && reachable.insert(r->name).second) mark(r->body);
    }
    for (auto& c : e.children) mark(c);
  };
  for (auto& r : rules)
    if (r.is_public && reachable.insert(r.name).second) mark(r.body);
  std::string out = "#JSGF V1.0;\ngrammar " + (name.empty() ? std::string("dubravka") : name) + ";\n";
  for (auto& r : rules) {
    if (!reachable.count(r.name)) continue;
    out += (r.is_public ? "public <" : "<") + r.name + "> = ";
    print(r.body, out, false);
    out += ";\n";
  }
  return out;
}

}  // namespace dubravka::asr
