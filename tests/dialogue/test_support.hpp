#pragma once
// Builds small scripts and drives an engine on a virtual clock.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "dubravka/dialogue/engine.hpp"
#include "dubravka/dialogue/script.hpp"

namespace dubravka::dialogue::testing {

// Wraps categories and declarations in the <aiml> root with both namespaces declared.
inline std::string aiml(const std::string& body) {
  return "<aiml version=\"1.0.1\" xmlns:d=\"https://dubravka.dev/ns/info-state\">\n" + body + "\n</aiml>\n";
}

inline std::shared_ptr<const Script> must_load(const std::string& text) {
  auto load = parse_script(text, "test.aiml");
  std::string problems;
  for (auto& p : load.problems) problems += p.to_string() + "\n";
  EXPECT_TRUE(load.usable()) << problems;
  return load.script;
}

inline std::string problems_of(const std::string& text) {
  auto load = parse_script(text, "bad.aiml");
  std::string out;
  for (auto& p : load.problems) out += p.to_string() + "\n";
  return out;
}

class Harness {
 public:
  explicit Harness(const std::string& script_text, EngineOptions options = {})
      : clock_(TimePoint{}), engine_(must_load(script_text), clock_, options) {}

  std::vector<Output> send(EventKind kind, const std::string& area = "", const std::string& text = "",
                           const std::string& value = "") {
    InputEvent e;
    e.kind = kind;
    e.area = area;
    e.text = text;
    e.value = value;
    e.time = clock_.now();
    return engine_.handle(e);
  }
  // The text of the single reply to `text` from `area`, "" when there is none.
  std::string say(const std::string& text, const std::string& area = "left") {
    auto outs = send(EventKind::Speech, area, text);
    return outs.empty() ? "" : outs.back().utterance.text;
  }
  std::vector<Output> wait(double seconds) {
    clock_.advance(from_seconds(seconds));
    return engine_.poll();
  }
  void advance(double seconds) { clock_.advance(from_seconds(seconds)); }
  TimePoint now() const { return clock_.now(); }
  Engine& engine() { return engine_; }

 private:
  VirtualClock clock_;
  Engine engine_;
};

#ifdef DUBRAVKA_SCRIPTS_DIR
// The tour script's text (scripts/dubrovnik.aiml).
inline std::string tour_script() {
  std::ifstream in(DUBRAVKA_SCRIPTS_DIR "/dubrovnik.aiml");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The tour with one visitor on the right who answered "no", then looked away in the first stop: she has
// just offered "Would you like to hear something else?" (state Choice; the offer not yet finished).
inline void reach_the_offer(Harness& h) {
  h.send(EventKind::Arrive, "right");
  h.send(EventKind::Finished);
  h.say("no", "right");
  h.send(EventKind::Finished);
  h.send(EventKind::Finished);
  h.send(EventKind::Attention, "right", "", "away");
  h.send(EventKind::Finished);
}
#endif

}  // namespace dubravka::dialogue::testing
