// libFuzzer target: kiosk configuration text (kiosk/config.hpp) through the parser and validator, and
// what --check-config prints of whatever it accepts.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "dubravka/kiosk/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const dubravka::kiosk::KioskConfig c = dubravka::kiosk::parse_kiosk_config(text, "/fuzz/kiosk.json");
    (void)c.cameras.size();
  } catch (const dubravka::InputError& e) {
    for (const auto& d : e.diagnostics()) (void)d.to_string();
  }
  return 0;
}
