#pragma once
// State shared by the parts of the script parser: namespaces, positions, problems found so far.
#include <string>
#include <vector>

#include <pugixml.hpp>

#include "dubravka/dialogue/script_problem.hpp"
#include "line_index.hpp"
#include "script_model.hpp"

namespace dubravka::dialogue {

enum class Space { Aiml, Extension, Other };

struct QName {
  Space space = Space::Other;
  std::string local;
};

class ParserContext {
 public:
  ParserContext(std::string_view text, std::filesystem::path file, std::vector<ScriptProblem>& problems);

  // Reads the root's xmlns declarations (only the root may declare them).
  void read_namespaces(const pugi::xml_node& root);
  QName name_of(const pugi::xml_node& node) const;
  // The attribute `local` in the extension namespace (e.g. d:if), or an empty attribute.
  pugi::xml_attribute ext_attribute(const pugi::xml_node& node, std::string_view local) const;
  bool is_ext_attribute(const pugi::xml_attribute& a) const;

  Position position(const pugi::xml_node& node) const;
  void error(const pugi::xml_node& node, std::string reason);
  void warning(const pugi::xml_node& node, std::string reason);
  void problem(Severity severity, Position where, std::string reason);

  const std::filesystem::path& file() const { return file_; }

  // How deeply template elements nest right now; the parser stops at kMaxDepth so that no script
  // can exhaust the stack of the parser or of the engine that runs it.
  static constexpr int kMaxDepth = 64;
  int depth = 0;
  const LineIndex& lines() const { return lines_; }

 private:
  LineIndex lines_;
  std::filesystem::path file_;
  std::vector<ScriptProblem>& problems_;
  std::string default_ns_;
  std::vector<std::pair<std::string, std::string>> prefixes_;  // prefix -> namespace URI
};

// Builds template bodies (template_parser.cpp).
std::vector<Node> parse_template_body(const pugi::xml_node& parent, ParserContext& ctx);
// Resolves the d:to / d:priority / d:if attributes and d:bml child of one <template>.
Template parse_template(const pugi::xml_node& node, ParserContext& ctx);
// Words of a pattern, that or topic element: normalised, with <bot name> resolved.
std::vector<std::string> parse_pattern_words(const pugi::xml_node& node, ParserContext& ctx,
                                             const std::map<std::string, std::string>& bot);

}  // namespace dubravka::dialogue
