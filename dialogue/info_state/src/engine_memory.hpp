#pragma once
// What an Engine has learned and still waits for, apart from its script: the part a restarted dialogue
// must get back to continue as if it had never stopped (engine_state.cpp saves and restores it).
#include <algorithm>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dubravka/core/time.hpp"
#include "text_util.hpp"

namespace dubravka::dialogue {

struct Spoken {
  std::string bml_id;
  std::string text;         // what d:resume says again: for a resumed utterance, only the resumed part
  std::string full_text;    // the words of its BML speech, which the realizer's progress counts
  std::size_t reached = 0;  // index of the word starting the last sentence the realizer began to say
  std::optional<TimePoint> reached_at;  // when that sentence began (its first sample), when reported
  bool reply = false;       // an answer to a visitor: a newer question replaces it, it is not resumed
  bool resumable = true;    // false: its template says d:resumable="false", never resumed
  // When it became the first in the queue (decided with nothing queued, or its predecessor's end): when
  // it began, as far as the engine knows without the realizer's reports of sentence starts.
  std::optional<TimePoint> front_since;
  bool dropped = false;  // the realizer removed it before it began (transient: consumed at once)
  // Paused by the realizer since (a visitor speaking over her): she stopped there, not at the answer.
  std::optional<TimePoint> paused_at;

  // After an interruption at `cut`: the sentence that was cut off and all after it. A sentence cut off
  // once most of it was said (by the time its words take at her pace) counts as said: the rest starts
  // after it, and "" when that was the last one. A sentence not yet begun resumes the whole part.
  // `reports`: the realizer reports each sentence it begins, so the one cut off is the last reported;
  // without them the sentences are counted off at her pace from when the line began (front_since).
  std::string rest(TimePoint cut, bool reports = true) const {
    if (paused_at && *paused_at < cut) cut = *paused_at;
    auto words = split_words(full_text);
    if (reached >= words.size()) return text;
    // The realizer reports every mark it passes, beats on single words too: back to the sentence's start.
    std::size_t from = reached;
    while (from > 0 && !ends_sentence(words[from - 1])) --from;
    // The resumable part is the end of full_text (a resumed utterance also says "As I was saying: ").
    const std::size_t resumable_from = words.size() - std::min(words.size(), split_words(text).size());
    const auto began = reached_at ? reached_at : reports ? std::nullopt : front_since;
    if (began) {
      double said = to_seconds(cut - *began);
      while (from < words.size()) {
        std::size_t to = from;
        while (to < words.size() && !ends_sentence(words[to])) ++to;
        const double takes = kSecondsPerWord * static_cast<double>(to + 1 - from);
        if (said >= 0.5 * takes) from = to + 1;
        // A reported sentence start is where she is: the next sentence has not begun before its report.
        if (reached_at || said < takes) break;
        said -= takes;
      }
    }
    if (from <= resumable_from) return text;
    std::string out;
    for (std::size_t i = from; i < words.size(); ++i) out += (out.empty() ? "" : " ") + words[i];
    return out;
  }
  static constexpr double kSecondsPerWord = 0.35;  // her voice's pace (espeak-ng at 175 words a minute)
};

struct PendingTimer {
  std::string name;
  TimePoint due;
  std::uint64_t order = 0;
  // With EngineOptions::timers_after_speech, a timer waits for the end of what its template says (the
  // block id; "" while the template still runs) and then starts to run; nullopt once it runs.
  std::optional<std::string> after_block;
  Duration length{};
};

struct EngineMemory {
  std::mt19937 rng;
  std::map<std::string, std::string> vars;
  std::string state;
  std::vector<std::string> that;
  bool left_present = false, right_present = false, left_away = false, right_away = false;
  std::deque<Spoken> queue;  // blocks sent and not yet reported finished, oldest first
  std::optional<Spoken> interrupted;
  std::string last_text;              // for d:repeat
  std::vector<PendingTimer> timers;
  std::uint64_t timer_order = 0;
  std::optional<TimePoint> held_since;  // timers held while a visitor speaks
  std::set<std::string> away_heard;     // areas whose look away some state answered already
  std::set<std::string> away_deferred;  // looked away while she spoke: heard when she finishes, if still away
  int bml_count = 0;
  TimePoint now{};
};

struct Script;

// The memory as JSON, with the script it belongs to (file name and number of categories).
nlohmann::json save_memory(const EngineMemory& memory, const Script& script);
// The memory saved by save_memory for `script`; `fresh` is a new engine's memory (the variables every
// saved state must have). Throws std::invalid_argument naming what does not fit.
EngineMemory restore_memory(const nlohmann::json& saved, const Script& script, const EngineMemory& fresh);

}  // namespace dubravka::dialogue
