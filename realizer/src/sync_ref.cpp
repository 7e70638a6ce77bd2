#include "dubravka/realizer/sync_ref.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <vector>

namespace dubravka::realizer {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

bool is_name(std::string_view s) {
  if (s.empty()) return false;
  unsigned char first = static_cast<unsigned char>(s.front());
  if (!std::isalpha(first) && first != '_') return false;
  for (char c : s) {
    unsigned char u = static_cast<unsigned char>(c);
    if (!std::isalnum(u) && c != '_' && c != '-' && c != '.') return false;
  }
  return true;
}

bool fail(std::string* error, std::string reason) {
  if (error) *error = std::move(reason);
  return false;
}

// "name[+|-offset]" -> name and offset. '-' is allowed inside names, so the offset starts at the last
// sign that is followed by a number.
bool split_offset(std::string_view part, std::string& name, double& offset, std::string* error) {
  part = trim(part);
  for (std::size_t i = part.size(); i-- > 1;) {
    if (part[i] != '+' && part[i] != '-') continue;
    if (auto number = parse_number(part.substr(i))) {
      name = std::string(trim(part.substr(0, i)));
      offset = *number;
      return true;
    }
  }
  name = std::string(part);
  offset = 0;
  (void)error;
  return true;
}

}  // namespace

std::optional<double> parse_number(std::string_view text) {
  text = trim(text);
  if (text.empty() || text.size() > 64) return std::nullopt;
  for (char c : text) {
    if (!std::isdigit(static_cast<unsigned char>(c)) && c != '.' && c != '+' && c != '-' && c != 'e' && c != 'E')
      return std::nullopt;
  }
  std::string copy(text);
  char* end = nullptr;
  double value = std::strtod(copy.c_str(), &end);
  if (end != copy.c_str() + copy.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::string SyncRef::to_string() const {
  std::string out = block.empty() ? "" : block + ":";
  if (absolute()) return out + std::to_string(offset);
  out += behaviour + ":" + sync;
  if (offset > 0) out += "+" + std::to_string(offset);
  if (offset < 0) out += std::to_string(offset);
  return out;
}

std::optional<SyncRef> parse_sync_ref(std::string_view text, std::string* error) {
  text = trim(text);
  if (text.empty()) {
    fail(error, "empty sync reference");
    return std::nullopt;
  }
  std::vector<std::string_view> parts;
  std::size_t from = 0;
  while (true) {
    std::size_t colon = text.find(':', from);
    parts.push_back(trim(text.substr(from, colon == std::string_view::npos ? colon : colon - from)));
    if (colon == std::string_view::npos) break;
    from = colon + 1;
  }
  SyncRef ref;
  // A lone number, or a block id then a number: an absolute time.
  if (auto number = parse_number(parts.back()); number && parts.size() <= 2 &&
                                                !(parts.size() == 2 && parts[0] == "stroke")) {
    if (parts.size() == 2) {
      if (!is_name(parts[0])) {
        fail(error, "'" + std::string(text) + "': '" + std::string(parts[0]) + "' is not a block id");
        return std::nullopt;
      }
      ref.block = std::string(parts[0]);
    }
    ref.offset = *number;
    return ref;
  }
  // Leading block id when there are more parts than behaviour:sync or behaviour:stroke:N need.
  bool indexed = parts.size() >= 3 && !parts.back().empty() &&
                 std::isdigit(static_cast<unsigned char>(parts.back().front()));
  std::size_t needed = indexed ? 3 : 2;
  if (parts.size() != needed && parts.size() != needed + 1) {
    fail(error, "'" + std::string(text) + "' is not [block:]behaviour:sync[+/-offset]");
    return std::nullopt;
  }
  std::size_t first = parts.size() - needed;
  if (first == 1) ref.block = std::string(parts[0]);
  ref.behaviour = std::string(parts[first]);
  std::string last;
  split_offset(parts.back(), last, ref.offset, error);
  if (indexed) {
    if (parts[first + 1] != "stroke") {
      fail(error, "'" + std::string(text) + "': only stroke takes an index");
      return std::nullopt;
    }
    char* end = nullptr;
    long n = std::strtol(last.c_str(), &end, 10);
    if (end != last.c_str() + last.size() || n < 1 || n > 1000) {
      fail(error, "'" + std::string(text) + "': stroke index must be a whole number from 1");
      return std::nullopt;
    }
    ref.sync = "stroke:" + std::to_string(n);
  } else {
    ref.sync = last;
  }
  if ((!ref.block.empty() && !is_name(ref.block)) || !is_name(ref.behaviour) ||
      (!indexed && !is_name(ref.sync))) {
    fail(error, "'" + std::string(text) + "' is not [block:]behaviour:sync[+/-offset] (bad name)");
    return std::nullopt;
  }
  return ref;
}

}  // namespace dubravka::realizer
