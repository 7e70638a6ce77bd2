#include "json_checker.hpp"

#include <cmath>

namespace dubravka {

std::optional<nlohmann::json> JsonChecker::parse() {
  try {
    return json::parse(text_);
  } catch (const json::parse_error& e) {
    const std::size_t at = e.byte > 0 ? e.byte - 1 : 0;
    auto [line, column] = line_column_at(text_, at);
    std::string what = e.what();
    // nlohmann's text starts with "[json.exception.parse_error.101] parse error at line 1, column 2: ".
    if (auto colon = what.find(": "); colon != std::string::npos && what.find("parse error") != std::string::npos)
      what = what.substr(colon + 2);
    errors_.push_back(Diagnostic{file_, line, column, "invalid JSON: " + what});
    return std::nullopt;
  } catch (const json::exception& e) {  // e.g. a number too large for any type
    errors_.push_back(Diagnostic{file_, 0, 0, std::string("unreadable JSON: ") + e.what()});
    return std::nullopt;
  }
}

JsonChecker::Path JsonChecker::Path::key(std::string k) const {
  Path p = *this;
  p.steps.push_back(JsonStep{std::move(k), 0, false});
  return p;
}

JsonChecker::Path JsonChecker::Path::index(std::size_t i) const {
  Path p = *this;
  p.steps.push_back(JsonStep{{}, i, true});
  return p;
}

std::string JsonChecker::Path::to_string() const {
  std::string out;
  for (const auto& s : steps) {
    if (s.is_index) {
      out += "[" + std::to_string(s.index) + "]";
    } else {
      if (!out.empty()) out += ".";
      out += s.key;
    }
  }
  return out;
}

int JsonChecker::line_of(const Path& at) const {
  // The deepest part of the path that exists: a missing key is reported where its object is.
  for (std::size_t n = at.steps.size() + 1; n-- > 0;) {
    std::vector<JsonStep> prefix(at.steps.begin(), at.steps.begin() + static_cast<std::ptrdiff_t>(n));
    if (auto offset = locate_json_value(text_, prefix)) return line_column_at(text_, *offset).first;
  }
  return 0;
}

void JsonChecker::add(std::vector<Diagnostic>& list, const Path& at, const std::string& reason) {
  const std::string where = at.to_string();
  list.push_back(Diagnostic{file_, line_of(at), 0, where.empty() ? reason : where + ": " + reason});
}

const nlohmann::json* JsonChecker::field(const json& obj, const Path& at, const char* key, bool required) {
  auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) {
    if (required) error(at.key(key), "missing (required)");
    return nullptr;
  }
  return &*it;
}

std::optional<std::string> JsonChecker::string(const json& obj, const Path& at, const char* key, bool required) {
  const json* v = field(obj, at, key, required);
  if (!v) return std::nullopt;
  if (!v->is_string()) {
    error(at.key(key), "must be a string, not " + std::string(v->type_name()));
    return std::nullopt;
  }
  return v->get<std::string>();
}

std::optional<double> JsonChecker::number(const json& obj, const Path& at, const char* key, bool required) {
  const json* v = field(obj, at, key, required);
  if (!v) return std::nullopt;
  if (!v->is_number() || !std::isfinite(v->get<double>())) {
    error(at.key(key), "must be a number, not " + std::string(v->type_name()));
    return std::nullopt;
  }
  return v->get<double>();
}

std::optional<long long> JsonChecker::integer(const json& obj, const Path& at, const char* key, bool required) {
  const json* v = field(obj, at, key, required);
  if (!v) return std::nullopt;
  if (!v->is_number_integer()) {
    error(at.key(key), "must be a whole number, not " + v->dump());
    return std::nullopt;
  }
  return v->get<long long>();
}

const nlohmann::json* JsonChecker::array(const json& obj, const Path& at, const char* key, bool required) {
  const json* v = field(obj, at, key, required);
  if (!v) return nullptr;
  if (!v->is_array()) {
    error(at.key(key), "must be an array, not " + std::string(v->type_name()));
    return nullptr;
  }
  return v;
}

const nlohmann::json* JsonChecker::object(const json& obj, const Path& at, const char* key, bool required) {
  const json* v = field(obj, at, key, required);
  if (!v) return nullptr;
  if (!v->is_object()) {
    error(at.key(key), "must be an object, not " + std::string(v->type_name()));
    return nullptr;
  }
  return v;
}

}  // namespace dubravka
