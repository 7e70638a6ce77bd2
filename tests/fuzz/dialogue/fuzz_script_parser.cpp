// Any bytes as a dialogue script: parsing and checking must never crash, and a script that passes the
// checks must run a short session (arrivals, speech built from its own words, timers, departures)
// without crashing either.
//   fuzz_script_parser -max_total_time=600 -dict=tests/fuzz/dialogue/aiml.dict CORPUS_DIR scripts/
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "dubravka/dialogue/engine.hpp"
#include "dubravka/dialogue/script.hpp"

using namespace dubravka;
using namespace dubravka::dialogue;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  auto load = parse_script(text, "fuzz.aiml");
  if (!load.usable()) return 0;

  VirtualClock clock;
  Engine engine(load.script, clock);
  auto send = [&](EventKind kind, const char* area, std::string words = "", const char* value = "") {
    InputEvent e;
    e.kind = kind;
    e.area = area;
    e.text = std::move(words);
    e.value = value;
    e.time = clock.now();
    engine.handle(e);
  };
  send(EventKind::Arrive, "left");
  send(EventKind::Arrive, "right");
  // Speech made of the script's own text, so patterns have a chance to match.
  for (std::size_t at = 0; at < text.size() && at < 2000; at += 97) {
    send(EventKind::Speech, at % 2 ? "left" : "right", std::string(text.substr(at, 40)));
    send(EventKind::Finished, "");
  }
  send(EventKind::Unrecognized, "left");
  send(EventKind::Collision, "");
  send(EventKind::Attention, "left", "", "away");
  send(EventKind::Observer, "");
  clock.advance(std::chrono::minutes(10));
  engine.poll();
  send(EventKind::Leave, "left");
  send(EventKind::Leave, "right");
  (void)engine.grammar();
  return 0;
}
