#pragma once
// What the parser makes of a BML document: blocks of behaviours and constraints, still unresolved
// (sync points hold reference text). Both BML 1.0 and the RealActor dialect map onto this.
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dubravka::realizer {

enum class BehaviourType {
  Speech, Gesture, Pointing, Head, HeadDirectionShift, Gaze, GazeShift, Face, FaceLexeme, FaceShift,
  FaceFacs, Posture, PostureShift, Locomotion, Wait,
  Emit,       // RealActor <emit>: an application event at one point in time
  Interrupt,  // bmla:interrupt: ends another block when its start is reached
  Activate,   // bmla:activate: starts a preplanned block when its start is reached
};
std::string_view type_name(BehaviourType type);

struct SourcePos {
  int line = 0;  // 1-based; 0 when unknown
  int column = 0;
  bool operator==(const SourcePos&) const = default;
};

// Warning types of BML 1.0 warningFeedback.
namespace warning {
inline constexpr std::string_view kParsingFailure = "PARSING_FAILURE";
inline constexpr std::string_view kNoSuchTarget = "NO_SUCH_TARGET";
inline constexpr std::string_view kImpossibleToSchedule = "IMPOSSIBLE_TO_SCHEDULE";
inline constexpr std::string_view kBehaviourTypeNotSupported = "BEHAVIOR_TYPE_NOT_SUPPORTED";
inline constexpr std::string_view kCustomBehaviourNotSupported = "CUSTOM_BEHAVIOUR_NOT_SUPPORTED";
inline constexpr std::string_view kCustomAttributeNotSupported = "CUSTOM_ATTRIBUTE_NOT_SUPPORTED";
inline constexpr std::string_view kCannotCreateBehaviour = "CANNOT_CREATE_BEHAVIOR";
// Not in BML 1.0: a speech that started but could not be spoken (its synthesis failed).
inline constexpr std::string_view kSpeechFailed = "SPEECH_FAILED";
}  // namespace warning

struct Warning {
  std::string id;    // "bml1" or "bml1:nod1" (what it concerns)
  std::string type;  // one of warning::k*
  std::string text;
  SourcePos pos;
  bool operator==(const Warning&) const = default;
};

// A <sync id> inside speech text: it falls before word `word_index` (== words.size(): at the end).
struct SpeechMark {
  std::string id;
  std::size_t word_index = 0;
  std::optional<double> time;  // RealActor <sync time="s">: measured in the audio file
};

struct BehaviourSpec {
  BehaviourType type = BehaviourType::Wait;
  std::string element;  // element name as written, e.g. "head" or "bmla:interrupt"
  std::string id;
  std::vector<std::pair<std::string, std::string>> syncs;  // sync point name -> reference text
  std::map<std::string, std::string> attributes;           // lexeme, mode, target, ... (normalised)
  std::map<std::string, std::string> custom_attributes;    // from other namespaces: kept, not used
  std::vector<std::string> words;                          // speech text, split at blanks
  std::vector<SpeechMark> marks;
  std::string audio_file;                                  // RealActor <speech><file ref>
  std::vector<std::string> descriptions;                   // <description type> alternatives seen
  std::string description_used;                            // the type realised instead of the core element, or ""
  std::string event_id, event_text;                        // RealActor <emit><event>
  bool required = false;
  SourcePos pos;

  std::string attribute(const std::string& name, const std::string& fallback = {}) const;
  double number(const std::string& name, double fallback) const;
};

enum class ConstraintKind { Synchronize, Before, After };

struct ConstraintSpec {
  ConstraintKind kind = ConstraintKind::Synchronize;
  std::string id;
  std::string ref;                // before/after: the reference point R
  std::vector<std::string> refs;  // the <sync ref> children
  bool required = false;
  SourcePos pos;
};

struct BlockSpec {
  std::string id;
  std::string character;               // characterId; empty: the realizer's character
  std::string composition = "MERGE";   // MERGE, APPEND, REPLACE or APPEND-AFTER
  std::vector<std::string> append_after;
  std::vector<std::string> chunk_after;  // bmla:chunkAfter="bml1": starts as bml1 retracts, cutting its retraction
  std::vector<std::string> interrupts;  // bmla:interrupt="bml1 bml2": blocks this one ends when scheduled
  std::vector<std::string> on_start;    // bmla:onStart="bml2": preplanned blocks this one starts with it
  bool preplan = false;                 // bmla:preplan="true": planned now, started by an activation
  std::vector<BehaviourSpec> behaviours;
  std::vector<ConstraintSpec> constraints;
  std::vector<Warning> warnings;       // found while parsing this block
  SourcePos pos;
};

struct ParseResult {
  std::vector<BlockSpec> blocks;
  std::vector<Warning> warnings;  // about the document or blocks that were rejected as a whole
  bool malformed = false;         // not well-formed XML: nothing was parsed
};

}  // namespace dubravka::realizer
