// libFuzzer target: session.json and expected.json text through the parsers and validators.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "dubravka/core/session.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    dubravka::Session s = dubravka::parse_session(text, "/fuzz/session.json");
    (void)dubravka::session_to_json(s).dump();
  } catch (const dubravka::InputError& e) {
    for (const auto& d : e.diagnostics()) (void)d.to_string();
  }
  try {
    (void)dubravka::parse_expectations(text, "/fuzz/expected.json", std::chrono::seconds(30));
  } catch (const dubravka::InputError&) {
  }
  return 0;
}
