// The JSGF lexer: words, quoted tokens, rule names, weights, tags and symbols, with line and column.
#include "jsgf_lexer.hpp"

#include <cctype>

namespace dubravka::asr::jsgf_detail {
namespace {

bool is_special(char c) {
  return std::isspace(static_cast<unsigned char>(c)) || std::string_view(";=|*+<>()[]{}/\"").find(c) != std::string_view::npos;
}

class Lexer {
 public:
  Lexer(std::string_view text, std::vector<Diagnostic>& problems, const std::filesystem::path& source)
      : text_(text), problems_(problems), source_(source) {}

  std::vector<Token> run() {
    std::vector<Token> out;
    while (true) {
      skip_space();
      Token t;
      t.line = line_;
      t.column = column_;
      if (pos_ >= text_.size()) {
        t.type = Token::Type::End;
        out.push_back(t);
        return out;
      }
      const char c = text_[pos_];
      if (c == '<') {
        advance();
        std::string name;
        while (pos_ < text_.size() && text_[pos_] != '>' && text_[pos_] != '\n' && text_[pos_] != ';') name += advance();
        if (pos_ >= text_.size() || text_[pos_] != '>') {
          problem(t.line, t.column, "rule name '<" + name + "' is not closed with '>'");
        } else {
          advance();
        }
        if (name.empty()) problem(t.line, t.column, "empty rule name '<>'");
        for (char ch : name)
          if (std::isspace(static_cast<unsigned char>(ch))) {
            problem(t.line, t.column, "rule name '<" + name + ">' contains a space");
            break;
          }
        t.type = Token::Type::RuleName;
        t.text = name;
      } else if (c == '"') {
        advance();
        std::string q;
        while (pos_ < text_.size() && text_[pos_] != '"' && text_[pos_] != '\n') {
          if (text_[pos_] == '\\' && pos_ + 1 < text_.size()) advance();
          q += advance();
        }
        if (pos_ >= text_.size() || text_[pos_] != '"') {
          problem(t.line, t.column, "quoted token is not closed");
        } else {
          advance();
        }
        t.type = Token::Type::Quoted;
        t.text = q;
      } else if (c == '/') {
        advance();
        std::string w;
        while (pos_ < text_.size() && text_[pos_] != '/' && text_[pos_] != '\n' && text_[pos_] != ';') w += advance();
        if (pos_ >= text_.size() || text_[pos_] != '/') {
          problem(t.line, t.column, "weight '/" + w + "' is not closed with '/'");
        } else {
          advance();
        }
        t.type = Token::Type::Weight;
        t.text = w;
      } else if (c == '{') {
        advance();
        std::string tag;
        while (pos_ < text_.size() && text_[pos_] != '}') tag += advance();
        if (pos_ >= text_.size()) {
          problem(t.line, t.column, "tag '{' is not closed with '}'");
        } else {
          advance();
        }
        t.type = Token::Type::Tag;
        t.text = tag;
      } else if (std::string_view(";=|*+>()[]}").find(c) != std::string_view::npos) {
        advance();
        t.type = Token::Type::Symbol;
        t.symbol = c;
      } else {
        std::string w;
        while (pos_ < text_.size() && !is_special(text_[pos_])) w += advance();
        t.type = Token::Type::Word;
        t.text = w;
      }
      out.push_back(std::move(t));
    }
  }

 private:
  char advance() {
    const char c = text_[pos_++];
    if (c == '\n') {
      ++line_;
      column_ = 1;
    } else {
      ++column_;
    }
    return c;
  }
  void skip_space() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (std::isspace(static_cast<unsigned char>(c))) {
        advance();
      } else if (c == '/' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '/') {
        while (pos_ < text_.size() && text_[pos_] != '\n') advance();
      } else if (c == '/' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '*') {
        const int l = line_, col = column_;
        advance();
        advance();
        bool closed = false;
        while (pos_ < text_.size()) {
          if (text_[pos_] == '*' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '/') {
            advance();
            advance();
            closed = true;
            break;
          }
          advance();
        }
        if (!closed) problem(l, col, "comment '/*' is not closed with '*/'");
      } else {
        break;
      }
    }
  }
  void problem(int line, int column, std::string reason) { problems_.push_back({source_, line, column, std::move(reason)}); }

  std::string_view text_;
  std::vector<Diagnostic>& problems_;
  const std::filesystem::path& source_;
  std::size_t pos_ = 0;
  int line_ = 1, column_ = 1;
};

}  // namespace

std::vector<Token> lex(std::string_view text, std::vector<Diagnostic>& problems, const std::filesystem::path& source) {
  return Lexer(text, problems, source).run();
}

}  // namespace dubravka::asr::jsgf_detail
