#pragma once
// BML 1.0 feedback elements as one-line XML (plus RealActor-style <emit> events).
#include <string>
#include <string_view>

#include "dubravka/core/time.hpp"
#include "dubravka/realizer/bml_document.hpp"
#include "dubravka/realizer/planner.hpp"

namespace dubravka::realizer {

struct Feedback {
  // "blockProgress", "syncPointProgress", "warningFeedback", "predictionFeedback", "emit"; and the
  // notices "blockPaused" / "blockResumed" of a started block (not BML feedback: they reach only the
  // observers added with notices, such as the speech player, never the bus; `xml` is empty).
  std::string kind;
  std::string block;  // BML block id
  std::string id;     // "bml1:start", "bml1:speech1:s1", a warning's id, or "bml1:emitter1"
  double global_time = 0;  // seconds on the realizer's time base
  std::string xml;
};

// Times are seconds, written with 3 decimals. `character` may be empty (then left out).
Feedback block_progress(const std::string& block, bool start, double global_time, const std::string& character);
Feedback sync_point_progress(const std::string& block, const std::string& behaviour, const std::string& sync,
                             double local_time, double global_time, const std::string& character);
Feedback warning_feedback(const std::string& block, const Warning& warning, double global_time, const std::string& character);
// The block's predicted start and end and every behaviour's predicted sync times (global seconds).
Feedback prediction_feedback(const PlannedBlock& block, double global_start, double global_time, const std::string& character);
Feedback emit_event(const std::string& block, const BehaviourSpec& emit, double global_time, const std::string& character);

std::string format_seconds(double t);

}  // namespace dubravka::realizer
