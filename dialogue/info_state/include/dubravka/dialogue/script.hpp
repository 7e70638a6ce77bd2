#pragma once
// Loading a script. The language is AIML 1.0.1 plus elements and attributes in the namespace
// kExtensionNamespace (prefix "d" by convention); scripts/README.md describes it.
#include <filesystem>
#include <memory>
#include <string_view>
#include <vector>

#include "dubravka/dialogue/script_problem.hpp"

namespace dubravka::dialogue {

inline constexpr std::string_view kExtensionNamespace = "https://dubravka.dev/ns/info-state";
inline constexpr std::string_view kAimlNamespace = "http://alicebot.org/2001/AIML-1.0.1";

struct Script;  // the parsed script; opaque outside the engine

struct ScriptLoad {
  std::shared_ptr<const Script> script;  // null when the text is not even well-formed XML
  std::vector<ScriptProblem> problems;   // parse errors, then the checks' findings, in file order
  bool usable() const { return script != nullptr && !has_errors(problems); }
};

// Parses and checks script text; `file` is used in positions. Never throws on bad input.
ScriptLoad parse_script(std::string_view text, const std::filesystem::path& file);
ScriptLoad load_script(const std::filesystem::path& file);

// For the kiosk: the script, or InputError listing every error (warnings are not fatal), so the
// kiosk refuses to start and names each problem with its position.
std::shared_ptr<const Script> require_usable_script(const std::filesystem::path& file);

// Number of categories, for reports and benchmarks.
std::size_t category_count(const Script& script);

}  // namespace dubravka::dialogue
