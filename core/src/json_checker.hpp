#pragma once
// Reads fields out of parsed JSON while collecting problems that name the line of each field.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dubravka/core/diagnostic.hpp"
#include "json_locate.hpp"

namespace dubravka {

class JsonChecker {
 public:
  using json = nlohmann::json;

  JsonChecker(std::string_view text, std::filesystem::path file) : text_(text), file_(std::move(file)) {}

  // Parses the text; on a syntax error records it (with line and column) and returns nullopt.
  std::optional<json> parse();

  // A path inside the document, written like "cameras[0].fps" in messages.
  struct Path {
    std::vector<JsonStep> steps;
    Path key(std::string k) const;
    Path index(std::size_t i) const;
    std::string to_string() const;
  };

  void error(const Path& at, const std::string& reason) { add(errors_, at, reason); }
  void warning(const Path& at, const std::string& reason) { add(warnings_, at, reason); }
  int line_of(const Path& at) const;

  // Field readers: record a problem and return nullopt when the field is missing (if required) or of
  // the wrong kind.
  std::optional<std::string> string(const json& obj, const Path& at, const char* key, bool required = true);
  std::optional<double> number(const json& obj, const Path& at, const char* key, bool required = true);
  std::optional<long long> integer(const json& obj, const Path& at, const char* key, bool required = true);
  const json* array(const json& obj, const Path& at, const char* key, bool required = true);
  const json* object(const json& obj, const Path& at, const char* key, bool required = true);

  bool ok() const { return errors_.empty(); }
  std::vector<Diagnostic>& errors() { return errors_; }
  std::vector<Diagnostic>& warnings() { return warnings_; }
  const std::filesystem::path& file() const { return file_; }

 private:
  void add(std::vector<Diagnostic>& list, const Path& at, const std::string& reason);
  const json* field(const json& obj, const Path& at, const char* key, bool required);

  std::string_view text_;
  std::filesystem::path file_;
  std::vector<Diagnostic> errors_;
  std::vector<Diagnostic> warnings_;
};

}  // namespace dubravka
