#include "dubravka/kiosk/state_recognition.hpp"

#include <cstdio>
#include <set>
#include <stdexcept>
#include <variant>

#include "dubravka/asr/audio.hpp"
#include "dubravka/asr/listener.hpp"
#include "dubravka/core/clock.hpp"
#include "dubravka/core/diagnostic.hpp"
#include "dubravka/dialogue/engine.hpp"
#include "dubravka/dialogue/state_grammar.hpp"
#include "dubravka/dialogue/transcript.hpp"

namespace dubravka::kiosk {
namespace {

RecognitionGrammar to_message(const dialogue::Grammar& g, const std::string& state) {
  RecognitionGrammar out;  // as the dialogue's bus adapter publishes it
  out.name = state;
  out.jsgf = g.jsgf;
  out.keywords = g.keywords;
  out.sentences = g.sentences;
  return out;
}

std::string describe(const asr::Decoded& d) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.1fs", d.audio_seconds);
  std::string out = buf;
  if (d.non_speech) {
    std::snprintf(buf, sizeof buf, " not speech (spectral change %.2f dB, voiced %.2f)", d.spectral_change_db, d.voiced_fraction);
    return out + buf;
  }
  for (auto& a : d.attempts) {
    std::snprintf(buf, sizeof buf, "%.1f/%.1f/%.1f %.2fs", a.utterance_llr, a.worst_word_llr, a.whole_llr, a.speech_left_out);
    out += " | " + a.pass + " '" + a.text + "' " + buf + (a.accepted ? " accepted" : " rejected");
  }
  for (auto& a : d.alternatives) out += " | or '" + a + "'";
  return out;
}

}  // namespace

RecognitionGrammar state_recognition(const std::filesystem::path& script, const std::string& state,
                                     const std::vector<std::string>& after) {
  auto loaded = dialogue::require_usable_script(script);  // InputError with every problem
  if (after.empty()) {
    try {
      return to_message(dialogue::state_grammar(*loaded, state), state);
    } catch (const std::invalid_argument& e) {
      throw InputError(Diagnostic{script, 0, 0, e.what()});
    }
  }
  VirtualClock clock;
  dialogue::Engine engine(loaded, clock);
  std::set<std::string> present;
  for (std::size_t i = 0; i < after.size(); ++i) {
    const std::string where = "--after \"" + after[i] + "\"";
    dialogue::ChatInput input;
    try {
      input = dialogue::parse_chat_line(after[i], clock.now());
    } catch (const std::invalid_argument& e) {
      throw InputError(Diagnostic{script, 0, 0, where + ": " + e.what()});
    }
    if (auto* cmd = std::get_if<dialogue::ChatCommand>(&input)) {
      if (cmd->name == "wait") {
        clock.advance(from_seconds(cmd->seconds));
        engine.poll();
      }
      continue;
    }
    auto& event = std::get<dialogue::InputEvent>(input);
    if (event.kind == dialogue::EventKind::Arrive) present.insert(event.area);
    if (event.kind == dialogue::EventKind::Leave) present.erase(event.area);
    if (event.kind == dialogue::EventKind::Speech && !event.area.empty() && !present.count(event.area)) {
      dialogue::InputEvent arrive;
      arrive.kind = dialogue::EventKind::Arrive;
      arrive.area = event.area;
      arrive.time = clock.now();
      engine.handle(arrive);
      present.insert(event.area);
    }
    engine.handle(event);
  }
  if (engine.state() != state) {
    try {
      dialogue::state_grammar(*loaded, state);  // an unknown state is named as such
    } catch (const std::invalid_argument& e) {
      throw InputError(Diagnostic{script, 0, 0, e.what()});
    }
    throw InputError(Diagnostic{script, 0, 0, "after the --after lines the dialogue is in state '" + engine.state() + "', not '" + state + "'"});
  }
  return to_message(engine.grammar(), state);
}

struct StateHearing::Impl {
  explicit Impl(asr::RecognizerOptions recognizer) : listener({}, std::move(recognizer)) {}
  asr::Listener listener;
};

StateHearing::StateHearing(const std::filesystem::path& script, const std::string& state, const std::vector<std::string>& after,
                           asr::RecognizerOptions recognizer)
    : impl_(std::make_unique<Impl>(std::move(recognizer))) {
  impl_->listener.set_grammar(state_recognition(script, state, after));
}

StateHearing::StateHearing(const RecognitionGrammar& grammar, asr::RecognizerOptions recognizer)
    : impl_(std::make_unique<Impl>(std::move(recognizer))) {
  impl_->listener.set_grammar(grammar);
}

void StateHearing::set_grammar(const RecognitionGrammar& grammar) { impl_->listener.set_grammar(grammar); }

StateHearing::~StateHearing() = default;

Heard StateHearing::hear(const std::filesystem::path& wav) { return hear(asr::load_wav(wav).samples); }

Heard StateHearing::hear(std::span<const std::int16_t> samples_16k) {
  Heard h;
  for (auto& d : impl_->listener.listen(samples_16k)) {
    ++h.utterances;
    h.decisions.push_back(describe(d));
    if (!d.recognized) continue;
    ++h.recognized;
    h.alternatives = h.recognized == 1 ? d.alternatives : std::vector<std::string>{};
    h.text += (h.text.empty() ? "" : " ") + d.text;
    h.words.insert(h.words.end(), d.words.begin(), d.words.end());
  }
  return h;
}

std::string hear(const std::filesystem::path& script, const std::string& state, const std::filesystem::path& wav) {
  return StateHearing(script, state).hear(wav).text;
}

}  // namespace dubravka::kiosk
