// The JSGF reader: parser and checks (parse_jsgf) over jsgf_lexer.cpp's tokens, and keyword lists (parse_keywords).
#include "dubravka/asr/jsgf.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <functional>
#include <map>
#include <sstream>

#include "dubravka/core/diagnostic.hpp"

#include "jsgf_lexer.hpp"
#include "jsgf_util.hpp"

namespace dubravka::asr {
namespace {

using Kind = JsgfExpansion::Kind;
using jsgf_detail::collect_refs;
using jsgf_detail::lower;
using jsgf_detail::Token;

class Parser {
 public:
  Parser(std::vector<Token> tokens, std::vector<Diagnostic>& problems, const std::filesystem::path& source)
      : t_(std::move(tokens)), problems_(problems), source_(source) {}

  JsgfGrammar run() {
    JsgfGrammar g;
    // Header: "#JSGF V1.0 [encoding [locale]];"
    if (peek().type == Token::Type::Word && lower(peek().text) == "#jsgf") {
      next();
      while (!at_symbol(';') && peek().type != Token::Type::End) next();
      expect(';', "after the #JSGF header");
    } else {
      problem(peek(), "missing the '#JSGF V1.0;' header");
    }
    if (peek().type == Token::Type::Word && peek().text == "grammar") {
      next();
      if (peek().type == Token::Type::Word) {
        g.name = next().text;
      } else {
        problem(peek(), "expected the grammar's name after 'grammar'");
      }
      expect(';', "after the grammar name");
    } else {
      problem(peek(), "missing the 'grammar NAME;' declaration");
    }
    while (peek().type == Token::Type::Word && peek().text == "import") {
      problem(peek(), "'import' is not supported: put every rule in one grammar");
      skip_to_semicolon();
    }
    while (peek().type != Token::Type::End) {
      const std::size_t before = problems_.size();
      JsgfRule rule;
      rule.line = peek().line;
      if (peek().type == Token::Type::Word && peek().text == "public") {
        rule.is_public = true;
        next();
      }
      if (peek().type != Token::Type::RuleName) {
        problem(peek(), "expected a rule definition '<name> = ...;', found " + describe(peek()));
        skip_to_semicolon();
        continue;
      }
      rule.name = next().text;
      if (rule.name == "NULL" || rule.name == "VOID") problem(t_[pos_ - 1], "<" + rule.name + "> is reserved and cannot be defined");
      if (!at_symbol('=')) {
        problem(peek(), "expected '=' after <" + rule.name + ">");
        skip_to_semicolon();
        continue;
      }
      next();
      rule.body = alternatives();
      if (!at_symbol(';')) {
        problem(peek(), "expected ';' or '|' in rule <" + rule.name + ">, found " + describe(peek()));
        skip_to_semicolon();
        continue;
      }
      next();
      if (problems_.size() == before) g.rules.push_back(std::move(rule));
    }
    return g;
  }

 private:
  const Token& peek() const { return t_[pos_]; }
  const Token& next() {
    const Token& t = t_[pos_];
    if (t.type != Token::Type::End) ++pos_;
    return t;
  }
  bool at_symbol(char c) const { return peek().type == Token::Type::Symbol && peek().symbol == c; }
  void expect(char c, const std::string& where) {
    if (at_symbol(c)) {
      next();
    } else {
      problem(peek(), std::string("expected '") + c + "' " + where + ", found " + describe(peek()));
      skip_to_semicolon();
    }
  }
  void skip_to_semicolon() {
    while (peek().type != Token::Type::End && !at_symbol(';')) next();
    if (at_symbol(';')) next();
  }
  static std::string describe(const Token& t) {
    switch (t.type) {
      case Token::Type::End: return "the end of the grammar";
      case Token::Type::Word: return "'" + t.text + "'";
      case Token::Type::Quoted: return "\"" + t.text + "\"";
      case Token::Type::RuleName: return "<" + t.text + ">";
      case Token::Type::Weight: return "/" + t.text + "/";
      case Token::Type::Tag: return "{" + t.text + "}";
      case Token::Type::Symbol: return std::string("'") + t.symbol + "'";
    }
    return "?";
  }
  void problem(const Token& t, std::string reason) { problems_.push_back({source_, t.line, t.column, std::move(reason)}); }

  JsgfExpansion alternatives() {
    JsgfExpansion alt;
    alt.kind = Kind::Alternatives;
    alt.line = peek().line;
    alt.column = peek().column;
    bool any_weight = false;
    while (true) {
      double weight = 1.0;
      if (peek().type == Token::Type::Weight) {
        const Token& w = next();
        any_weight = true;
        double v = 0;
        auto res = std::from_chars(w.text.data(), w.text.data() + w.text.size(), v);
        if (res.ec != std::errc() || res.ptr != w.text.data() + w.text.size() || !(v >= 0) || v > 1e12) {
          problem(w, "weight '/" + w.text + "/' is not a non-negative number");
        } else {
          weight = v;
        }
      }
      alt.children.push_back(sequence());
      alt.weights.push_back(weight);
      if (!at_symbol('|')) break;
      next();
    }
    if (!any_weight) alt.weights.clear();
    if (alt.children.size() == 1 && alt.weights.empty()) return std::move(alt.children.front());
    return alt;
  }

  JsgfExpansion sequence() {
    JsgfExpansion seq;
    seq.kind = Kind::Sequence;
    seq.line = peek().line;
    seq.column = peek().column;
    while (true) {
      const Token& t = peek();
      const bool starts_item = t.type == Token::Type::Word || t.type == Token::Type::Quoted ||
                               t.type == Token::Type::RuleName || (t.type == Token::Type::Symbol && (t.symbol == '(' || t.symbol == '['));
      if (!starts_item) break;
      seq.children.push_back(item());
      if (++depth_guard_ > 100000) break;
    }
    if (seq.children.empty()) {
      problem(peek(), "expected a word, a <rule>, '(' or '[', found " + describe(peek()));
      return seq;
    }
    if (seq.children.size() == 1) return std::move(seq.children.front());
    return seq;
  }

  JsgfExpansion item() {
    if (++nesting_ > 200) {
      problem(peek(), "expression nested too deeply");
      skip_to_semicolon();
      --nesting_;
      return JsgfExpansion{Kind::Null, "", {}, {}, peek().line, peek().column};
    }
    const Token& t = next();
    JsgfExpansion e;
    e.line = t.line;
    e.column = t.column;
    if (t.type == Token::Type::Word || t.type == Token::Type::Quoted) {
      e.kind = Kind::Token;
      e.text = t.text;
      if (t.type == Token::Type::Quoted && t.text.find_first_not_of(" \t") == std::string::npos) problem(t, "empty quoted token");
    } else if (t.type == Token::Type::RuleName) {
      if (t.text == "NULL") {
        e.kind = Kind::Null;
      } else if (t.text == "VOID") {
        e.kind = Kind::Void;
      } else {
        e.kind = Kind::RuleRef;
        e.text = t.text;
      }
    } else if (t.symbol == '(' || t.symbol == '[') {
      const char close = t.symbol == '(' ? ')' : ']';
      JsgfExpansion inner = alternatives();
      if (!at_symbol(close)) {
        problem(peek(), std::string("expected '") + close + "' to close the '" + t.symbol + "' at line " + std::to_string(t.line) +
                            ":" + std::to_string(t.column) + ", found " + describe(peek()));
      } else {
        next();
      }
      if (t.symbol == '[') {
        e.kind = Kind::Optional;
        e.children.push_back(std::move(inner));
      } else {
        e = std::move(inner);
      }
    }
    while (true) {
      if (at_symbol('*') || at_symbol('+')) {
        const bool star = peek().symbol == '*';
        next();
        JsgfExpansion r;
        r.kind = star ? Kind::Star : Kind::Plus;
        r.line = e.line;
        r.column = e.column;
        r.children.push_back(std::move(e));
        e = std::move(r);
      } else if (peek().type == Token::Type::Tag) {
        next();  // tags carry no words
      } else {
        break;
      }
    }
    --nesting_;
    return e;
  }

  std::vector<Token> t_;
  std::size_t pos_ = 0;
  std::vector<Diagnostic>& problems_;
  const std::filesystem::path& source_;
  int nesting_ = 0;
  long depth_guard_ = 0;
};

}  // namespace

JsgfGrammar parse_jsgf(std::string_view text, const std::filesystem::path& source) {
  std::vector<Diagnostic> problems;
  if (text.size() > 4 * 1024 * 1024) throw InputError(Diagnostic{source, 0, 0, "grammar larger than 4 MiB"});
  if (text.find('\0') != std::string_view::npos) throw InputError(Diagnostic{source, 0, 0, "grammar contains a NUL byte (binary file?)"});
  Parser parser(jsgf_detail::lex(text, problems, source), problems, source);
  JsgfGrammar g = parser.run();

  std::map<std::string, const JsgfRule*> by_name;
  for (auto& r : g.rules) {
    auto [it, fresh] = by_name.emplace(r.name, &r);
    if (!fresh) problems.push_back({source, r.line, 0, "rule <" + r.name + "> is defined twice (first at line " + std::to_string(it->second->line) + ")"});
  }
  for (auto& r : g.rules) {
    std::vector<const JsgfExpansion*> refs;
    collect_refs(r.body, refs);
    for (auto* ref : refs)
      if (!g.find(ref->text)) problems.push_back({source, ref->line, ref->column, "rule <" + ref->text + "> is used but not defined"});
  }
  // Recursion: pocketsphinx handles only some forms of it; the dialogue never needs it.
  std::map<std::string, int> state;  // 0 new, 1 on the stack, 2 done
  std::function<bool(const JsgfRule&)> cyclic = [&](const JsgfRule& r) -> bool {
    state[r.name] = 1;
    std::vector<const JsgfExpansion*> refs;
    collect_refs(r.body, refs);
    for (auto* ref : refs) {
      const JsgfRule* d = g.find(ref->text);
      if (!d) continue;
      if (state[d->name] == 1) {
        problems.push_back({source, ref->line, ref->column, "rule <" + d->name + "> refers to itself (recursion is not supported; use + or *)"});
        return true;
      }
      if (state[d->name] == 0 && cyclic(*d)) return true;
    }
    state[r.name] = 2;
    return false;
  };
  for (auto& r : g.rules)
    if (state[r.name] == 0 && cyclic(r)) break;
  if (problems.empty()) {
    bool any_public = false;
    for (auto& r : g.rules) any_public = any_public || r.is_public;
    if (!any_public) problems.push_back({source, 0, 0, "no public rule: nothing to recognize"});
  }
  if (!problems.empty()) throw InputError(std::move(problems));
  return g;
}

std::vector<Keyword> parse_keywords(std::string_view text, const std::filesystem::path& source) {
  std::vector<Keyword> out;
  std::vector<Diagnostic> problems;
  if (text.find('\0') != std::string_view::npos) throw InputError(Diagnostic{source, 0, 0, "keyword list contains a NUL byte (binary file?)"});
  int line_no = 0;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string line(text.substr(start, end - start));
    ++line_no;
    start = end + 1;
    if (auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    Keyword k;
    if (auto slash = line.find('/'); slash != std::string::npos) {
      const auto close = line.find('/', slash + 1);
      const std::string num = close == std::string::npos ? "" : line.substr(slash + 1, close - slash - 1);
      char* endp = nullptr;
      const double v = num.empty() ? 0 : std::strtod(num.c_str(), &endp);
      if (close == std::string::npos || num.empty() || endp != num.c_str() + num.size() || !(v > 0) || v > 1e10 ||
          line.find_first_not_of(" \t\r", close + 1) != std::string::npos) {
        problems.push_back({source, line_no, static_cast<int>(slash) + 1, "bad threshold: write a positive number between slashes at the end, e.g. /1e-20/"});
        if (end >= text.size()) break;
        continue;
      }
      k.threshold = v;
      line.resize(slash);
    }
    std::istringstream in(line);
    std::string w;
    while (in >> w) {
      bool ok = true;
      for (unsigned char c : w) ok = ok && (std::isalnum(c) || c == '\'' || c == '-' || c == '_' || c >= 0x80);
      if (!ok) {
        problems.push_back({source, line_no, 0, "'" + w + "' is not a word (letters, digits, ' - _ only)"});
        break;
      }
      if (!k.phrase.empty()) k.phrase += ' ';
      k.phrase += lower(w);
    }
    if (!k.phrase.empty()) out.push_back(std::move(k));
    if (end >= text.size()) break;
  }
  if (!problems.empty()) throw InputError(std::move(problems));
  return out;
}

}  // namespace dubravka::asr
