// Load time of dubrovnik.aiml and of a generated 10,000-category script, and the latency from an
// input event to its utterance and BML block.
#include <benchmark/benchmark.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "dubravka/dialogue/engine.hpp"
#include "dubravka/dialogue/script.hpp"

namespace {

using namespace dubravka;
using namespace dubravka::dialogue;

std::string read_dubrovnik() {
  std::ifstream in(std::string(DUBRAVKA_SCRIPTS_DIR) + "/dubrovnik.aiml");
  std::stringstream s;
  s << in.rdbuf();
  if (s.str().empty()) throw std::runtime_error("cannot read dubrovnik.aiml");
  return s.str();
}

// 10,000 categories shaped like a real script: questions with wildcards, srai reductions, topics,
// conditional templates and a few states.
std::string generated_script(int categories) {
  std::string out = "<aiml version=\"1.0.1\" xmlns:d=\"https://dubravka.dev/ns/info-state\">\n"
                    "<d:variable name=\"Count\" type=\"int\"/>\n";
  int per_state = categories / 10;
  for (int st = 0; st < 10; ++st) {
    out += "<d:state name=\"S" + std::to_string(st) + "\"" + (st == 0 ? " initial=\"true\"" : "") + ">\n";
    for (int i = 0; i < per_state; ++i) {
      auto n = std::to_string(st * per_state + i);
      switch (i % 4) {
        case 0:
          out += "<category><pattern>WHAT IS PLACE " + n + "</pattern><template d:if=\"Count &gt; 3\">Often asked.</template>"
                 "<template><d:set var=\"Count\" add=\"1\"/>Place " + n + " is lovely.</template></category>\n";
          break;
        case 1:
          out += "<category><pattern>TELL ME ABOUT * " + n + "</pattern><template><srai>WHAT IS PLACE " +
                 std::to_string(st * per_state + i - 1) + "</srai></template></category>\n";
          break;
        case 2:
          out += "<topic name=\"T" + n + "\"><category><pattern>WHERE IS IT " + n +
                 "</pattern><template>Over there.</template></category></topic>\n";
          break;
        default:
          out += "<category><pattern>_ " + n + " *</pattern><template><d:goto state=\"S" + std::to_string((st + 1) % 10) +
                 "\"/>Number <star index=\"2\"/>.</template></category>\n";
      }
    }
    out += "</d:state>\n";
  }
  return out + "</aiml>\n";
}

void BM_LoadDubrovnik(benchmark::State& state) {
  auto text = read_dubrovnik();
  for (auto _ : state) {
    auto load = parse_script(text, "dubrovnik.aiml");
    if (!load.usable()) state.SkipWithError("dubrovnik.aiml has errors");
    benchmark::DoNotOptimize(load);
  }
}
BENCHMARK(BM_LoadDubrovnik)->Unit(benchmark::kMillisecond);

void BM_Load10000Categories(benchmark::State& state) {
  auto text = generated_script(10000);
  for (auto _ : state) {
    auto load = parse_script(text, "generated.aiml");
    if (!load.usable() || category_count(*load.script) != 10000) state.SkipWithError("generated script is wrong");
    benchmark::DoNotOptimize(load);
  }
}
BENCHMARK(BM_Load10000Categories)->Unit(benchmark::kMillisecond);

// One speech event through the Dubrovnik tour in the Tour state: match, run the template, build BML.
void BM_EventToBml(benchmark::State& state) {
  auto load = parse_script(read_dubrovnik(), "dubrovnik.aiml");
  VirtualClock clock;
  Engine engine(load.script, clock);
  auto event = [&](EventKind kind, std::string area, std::string text = "") {
    InputEvent e;
    e.kind = kind;
    e.area = std::move(area);
    e.text = std::move(text);
    e.time = clock.now();
    return e;
  };
  engine.handle(event(EventKind::Arrive, "left"));
  engine.handle(event(EventKind::Speech, "left", "yes"));
  const char* questions[] = {"How long does it take to walk around the walls?", "How much is the cable car?",
                             "When was the cathedral built?", "Where is it?", "blah blah blah"};
  std::size_t i = 0, outputs = 0;
  for (auto _ : state) {
    outputs += engine.handle(event(EventKind::Speech, "left", questions[i++ % 5])).size();
    outputs += engine.handle(event(EventKind::Finished, "")).size();
  }
  if (outputs == 0) state.SkipWithError("the engine said nothing");
  state.counters["events/iteration"] = 2;
}
BENCHMARK(BM_EventToBml)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
