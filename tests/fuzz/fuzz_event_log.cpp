// libFuzzer target: arbitrary bytes as an event log, read to the end in both modes.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "dubravka/core/event_log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const dubravka::MessageRegistry registry = dubravka::MessageRegistry::with_core_types();
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (bool strict : {false, true}) {
    std::istringstream in(text);
    try {
      dubravka::EventLogReader reader(in, "fuzz.jsonl", registry, dubravka::EventLogReadOptions{strict});
      while (auto m = reader.next()) (void)dubravka::encode_event_line(*m);
    } catch (const dubravka::InputError& e) {
      (void)e.what();
    }
  }
  return 0;
}
