#pragma once
// The information-state engine: events in, utterances with their BML out.
//
// On each event it updates the built-in variables, then looks for a category of the current state
// that the event triggers (recognized speech by AIML pattern priority, other events in file order),
// then for one among the GlobalState categories, and runs the first template whose conditions all
// hold. Timers run on the given Clock, never on the system clock directly.
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dubravka/core/behaviour_messages.hpp"
#include "dubravka/core/bus.hpp"
#include "dubravka/core/clock.hpp"
#include "dubravka/dialogue/input_event.hpp"
#include "dubravka/dialogue/script.hpp"

namespace dubravka::dialogue {

struct Output {
  Utterance utterance;
  BmlRequest bml;
  TimePoint time{};
  std::string trigger;  // what caused it, e.g. "speech left", "timer idle"
  // The d:id of every category that took part (the matched one, then those reached by srai).
  std::vector<std::string> answer_ids;
  // For speech that only a broad pattern matched: the retrieval's confidence (see retrieval.hpp).
  std::optional<double> confidence;
};

// What speech recognition should listen for in the current state.
struct Grammar {
  std::vector<std::string> keywords;  // every fixed word of the patterns that can match, sorted
  std::string jsgf;                   // the same patterns as a JSGF grammar
  std::vector<std::string> sentences; // language-model text when a pattern has wildcards ("*" = any words):
                                      // the patterns and the live categories' example questions
};

struct EngineOptions {
  std::uint32_t seed = 1;  // for <random>: the same seed gives the same choices
  int srai_depth_limit = 16;
  Bus* bus = nullptr;      // when given, every output is also published (dialogue.utterance, output.bml)
  // A timer started by a template that speaks runs from the end of that utterance (the Finished event
  // of its block) rather than from when it was decided: "no answer within 20 s" counts from the end of
  // the agent's question. Needs a realizer reporting block ends (the kiosk); off for a bare engine.
  bool timers_after_speech = false;
};

class Engine {
 public:
  // `script` comes from a usable() ScriptLoad; throws std::invalid_argument when it is null.
  Engine(std::shared_ptr<const Script> script, Clock& clock, EngineOptions options = {});
  ~Engine();
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  // Fires due timers, then handles the event. Returns everything the agent says, in order.
  std::vector<Output> handle(const InputEvent& event);
  // Fires the timers due at the clock's current time.
  std::vector<Output> poll();

  // The realizer began to say the sentence starting at `word_index` of the speech in block `bml_id`
  // (its syncPointProgress for the mark "w<index>" that every sentence start carries). An interrupted
  // utterance is resumed from the sentence that was cut off, not from its beginning.
  void progress(const std::string& bml_id, std::size_t word_index);
  // The same, with when that sentence began (its first sample; index 0: the speech's start): a sentence
  // cut off once most of it was said is then not said again.
  void progress(const std::string& bml_id, std::size_t word_index, TimePoint at);

  // The realizer removed block `bml_id` before it began (its warningFeedback "removed before it started":
  // a REPLACE the engine did not make, or a block it could not plan). Its line was never said: it is
  // said later as new (d:resume, InterruptedUnsaid) and its timers wait for the next line; with nothing
  // else queued she is silent, so the script hears `finished`. Returns what she says then.
  std::vector<Output> dropped(const std::string& bml_id);

  // The realizer paused block `bml_id` at `at` (its blockPaused: a visitor speaking over her), or let it
  // go on (paused false, its blockResumed). A line replaced while paused was cut where it paused, not
  // when the answer came; one that goes on has its sentences' times moved by the pause.
  void paused(const std::string& bml_id, bool paused, TimePoint at);

  // While a visitor speaks, the script's timers stand still (true); they go on from where they were
  // when the speech ends (false). A timer started by a template that speaks runs from the end of that
  // utterance with EngineOptions::timers_after_speech.
  void hold_timers(bool hold);

  const std::string& state() const;
  // The script it runs (a spoken evaluation builds the state's recognition from the same copy).
  const Script& script() const;
  std::optional<std::string> variable(const std::string& name) const;
  const std::map<std::string, std::string>& variables() const;
  Grammar grammar() const;
  // Run-time problems met so far (srai too deep, a value that does not fit its type, ...).
  const std::vector<std::string>& warnings() const;

  // Everything the engine knows and waits for (state, variables, the blocks being said, timers, its
  // random generator) as JSON: restore() into an engine of the same script continues exactly as this one
  // would (a dialogue process restarted mid-session). restore() throws std::invalid_argument naming
  // what does not fit (another script, a state it lacks, a missing or mistyped field), leaving the
  // engine as it was.
  nlohmann::json save() const;
  void restore(const nlohmann::json& saved);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace dubravka::dialogue
