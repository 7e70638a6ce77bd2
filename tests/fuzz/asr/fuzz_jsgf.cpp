// Any bytes as a grammar the dialogue might send, or as a keyword list: reading must never crash, and
// a grammar that reads must survive being simplified and written back out, and read again.
//   fuzz_jsgf -max_total_time=600 -dict=tests/fuzz/asr/jsgf.dict CORPUS_DIR tests/asr/data/
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "dubravka/asr/jsgf.hpp"
#include "dubravka/core/diagnostic.hpp"

using namespace dubravka;
using namespace dubravka::asr;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)parse_keywords(text, "fuzz.kws");
  } catch (const InputError&) {
  }
  try {
    JsgfGrammar g = parse_jsgf(text, "fuzz.jsgf");
    (void)g.words();
    const std::string out = g.to_text();
    JsgfGrammar again = parse_jsgf(out, "again.jsgf");  // what we write must read back
    if (again.to_text() != out) __builtin_trap();
    if (auto c = g.closed()) (void)parse_jsgf(c->to_text(), "closed.jsgf");
    (void)parse_jsgf(g.bounded().to_text(), "bounded.jsgf");
  } catch (const InputError&) {
  }
  return 0;
}
