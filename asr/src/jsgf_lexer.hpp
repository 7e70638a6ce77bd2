#pragma once
// The JSGF lexer's tokens (jsgf_lexer.cpp), read by the parser (jsgf_parser.cpp).
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "dubravka/core/diagnostic.hpp"

namespace dubravka::asr::jsgf_detail {

struct Token {
  enum class Type { Word, Quoted, RuleName, Weight, Tag, Symbol, End } type = Type::End;
  std::string text;
  char symbol = 0;
  int line = 1, column = 1;
};

// The tokens of a grammar text, ending with one of type End; problems name the source, line and column.
std::vector<Token> lex(std::string_view text, std::vector<Diagnostic>& problems, const std::filesystem::path& source);

}  // namespace dubravka::asr::jsgf_detail
