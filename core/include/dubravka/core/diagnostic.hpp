#pragma once
// Problems found in input files, each naming the file, the position and the reason.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace dubravka {

struct Diagnostic {
  std::filesystem::path file;
  int line = 0;    // 1-based; 0 when the problem concerns the whole file
  int column = 0;  // 1-based; 0 when unknown
  std::string reason;

  // "file:line:column: reason", leaving out what is unknown.
  std::string to_string() const;
};

// Thrown when an input cannot be used at all; carries every problem found, not only the first.
class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<Diagnostic> diagnostics);
  explicit InputError(Diagnostic diagnostic);
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

// 1-based line and column of a byte offset in text.
std::pair<int, int> line_column_at(std::string_view text, std::size_t offset);

}  // namespace dubravka
