#pragma once
// Messages between dialogue and realizer: what the agent should do (BML) and what it did (feedback).
// Plain values, so the two modules never include each other.
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace dubravka {

enum class BmlPriority { Normal, Merge, Interrupt };

// output.bml: one BML block (a complete <bml> element as XML text) for the realizer.
struct BmlRequest {
  static constexpr std::string_view kType = "output.bml";
  std::string character = "dubravka";
  std::string xml;
  BmlPriority priority = BmlPriority::Normal;
};
void to_json(nlohmann::json& j, const BmlRequest& r);
void from_json(const nlohmann::json& j, BmlRequest& r);

// dialogue.utterance: what the dialogue decided to say and to whom (before it becomes BML).
struct Utterance {
  static constexpr std::string_view kType = "dialogue.utterance";
  std::string text;
  std::string addressee;  // "left", "right" or "both"
  std::string state;      // the dialogue state that produced it
  std::string bml_id;     // id of the BML block carrying it
};
void to_json(nlohmann::json& j, const Utterance& u);
void from_json(const nlohmann::json& j, Utterance& u);

// realizer.feedback: one BML 1.0 feedback element (blockProgress, syncPointProgress, warningFeedback,
// predictionFeedback) as XML text, with its kind and ids for cheap filtering.
struct RealizerFeedback {
  static constexpr std::string_view kType = "realizer.feedback";
  std::string kind;   // "blockProgress", "syncPointProgress", "warningFeedback", "predictionFeedback", "emit"
  std::string block;  // BML block id
  std::string id;     // e.g. "bml1:start", "bml1:speech1:s1", or a warning type
  std::string xml;
  // The words of a block's warningFeedback when it was removed before it began (a REPLACE, or a plan
  // that failed): the dialogue reads them to know that its line was never said.
  static constexpr std::string_view kRemovedBeforeStarted = "removed before it started";
};
void to_json(nlohmann::json& j, const RealizerFeedback& f);
void from_json(const nlohmann::json& j, RealizerFeedback& f);

}  // namespace dubravka
