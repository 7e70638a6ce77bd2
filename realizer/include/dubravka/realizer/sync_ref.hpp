#pragma once
// BML sync references: "[block:]offset", "[block:]behaviour:sync[+|-offset]", "[block:]behaviour:stroke:N".
#include <optional>
#include <string>
#include <string_view>

namespace dubravka::realizer {

struct SyncRef {
  std::string block;      // empty: the block the reference stands in
  std::string behaviour;  // empty: an absolute time (offset seconds after block start)
  std::string sync;       // sync point name; "stroke:2" for the second stroke of a repeated behaviour
  double offset = 0;      // seconds added to the referenced point

  bool absolute() const { return behaviour.empty(); }
  std::string to_string() const;
};

// nullopt when the text does not follow the grammar; `error` then says why.
std::optional<SyncRef> parse_sync_ref(std::string_view text, std::string* error = nullptr);

// A finite decimal number, the whole text (surrounding blanks allowed).
std::optional<double> parse_number(std::string_view text);

}  // namespace dubravka::realizer
