#pragma once
// The parsed script: what the parser builds and the engine and checks read.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "condition.hpp"
#include "dubravka/core/behaviour_messages.hpp"
#include "dubravka/dialogue/input_event.hpp"

namespace dubravka::dialogue {

struct Position {
  int line = 0;
  int column = 0;
};

enum class VarType { String, Int, Bool };

struct VariableDecl {
  std::string name;
  VarType type = VarType::String;
  std::string initial;            // default value, already checked against the type
  bool reset_on_speech = false;   // back to the default whenever speech is understood
  bool builtin = false;           // maintained by the engine
  Position where;
};

enum class NodeKind {
  Text, Star, ThatStar, TopicStar, Srai, Sr, Set, Get, Think, Condition, Random, Bot,
  Uppercase, Lowercase,
  Effect,       // d:set: typed update of a variable (value, add)
  Goto,         // d:goto: change the dialogue state
  StartTimer,   // d:timer
  CancelTimer,  // d:cancel
  Resume,       // d:resume: the interrupted utterance again
  Repeat,       // d:repeat: the last utterance again ("pardon?")
};

struct Node;

// One <li> of a condition or random (or the block condition's single branch).
struct Branch {
  std::optional<std::string> name;   // predicate (multi-predicate form)
  std::optional<std::string> value;  // simple pattern; absent: default branch
  std::optional<Condition> test;     // d:if on the li: several variables at once
  std::vector<Node> body;
};

struct Node {
  NodeKind kind = NodeKind::Text;
  std::string text;   // Text: the words; Set/Get/Effect/Bot: name; Goto: state; timers: name
  std::string value;  // Effect: literal value; StartTimer: its from= ("now", "end" or "")
  long add = 0;       // Effect: increment when `has_add`
  bool has_add = false;
  double seconds = 0;  // StartTimer
  int index = 1;       // Star/ThatStar/TopicStar
  std::vector<Node> children;
  std::string condition_name;  // Condition: single-predicate form
  std::vector<Branch> branches;
  Position where;
};

struct Template {
  std::optional<Condition> condition;  // d:if: every comparison must hold
  bool conditional = false;            // has a d:if, even one too broken to parse
  std::vector<Node> body;
  std::string addressee;               // d:to ("" = the situation's default)
  std::optional<BmlPriority> priority;  // d:priority
  std::string author_bml;              // d:bml children as XML text
  // d:resumable="false": a line that only makes sense where it was said ("Never mind, ...", "could you
  // repeat?"): once cut off it is never said again by d:resume.
  bool resumable = true;
  Position where;
};

struct Category {
  EventKind trigger = EventKind::Speech;
  std::vector<std::string> pattern;  // normalised words and wildcards (Speech)
  std::vector<std::string> that;     // {"*"} when absent
  std::vector<std::string> topic;    // {"*"} when outside <topic>
  std::string event_value;           // Attention value / timer name to match ("" = any)
  std::vector<Template> templates;
  std::string state;                 // "" for GlobalState categories
  std::size_t order = 0;             // position in the file, for ties
  bool internal = false;             // d:internal="true": reached by srai only, left out of the ASR grammar
  Position where;
  // Robust matching (retrieval.hpp): d:id names the answer, d:example gives visitors' phrasings,
  // d:fallback="true" marks a broad pattern that a confident retrieval may override.
  std::string id;
  struct Example {
    std::string text;
    Position where;
  };
  std::vector<Example> examples;
  bool fallback = false;
  bool fallback_keeps = false;  // d:fallback="keep": answers itself when retrieval is not confident
};

struct StateDecl {
  std::string name;
  std::vector<std::size_t> categories;  // indices into Script::categories, file order
  Position where;
};

struct Script {
  std::filesystem::path file;
  std::map<std::string, VariableDecl> variables;
  std::vector<StateDecl> states;
  std::vector<std::size_t> global_categories;
  std::vector<Category> categories;
  std::map<std::string, std::string> bot;  // <d:bot name value>: read by <bot name>
  std::string initial_state;
  // <d:synonyms>: each set's phrases (normalised words) stand for its first phrase in retrieval.
  std::vector<std::vector<std::vector<std::string>>> synonyms;
  double match_threshold = 0.5;  // <d:match threshold>: least retrieval confidence to answer
  double classifier_weight = 0;  // <d:match classifier>: the learned classifier's share of the confidence
  // <d:match known-share>: how words that no category knows count against a question (retrieval.cpp):
  // all of them (On), none (Off), or only those of five letters or more (LongWords), so that a
  // filler misheard as "them" or "home" does not cost the answer.
  enum class KnownShare { On, Off, LongWords };
  KnownShare known_share = KnownShare::On;
  // <d:match decline-margin>: a tour answer whose lead over the best decline is under this is not
  // given (the catch-all asks again): "a pharmacy open tonight" is as much a decline as a topic.
  double decline_margin = 0;
  // <d:match known-floor>: a tour answer (not a decline) to a question of which less than this share
  // of the weight is known to some category loses confidence in proportion ("a museum of modern art
  // open late" is not about the opening hours of the sights).
  double known_floor = 0;
  // <d:match lead-margin>: an answer whose confidence is not more than this above the best other
  // answer's is not given (the catch-all asks again): two answers nearly as likely (match12).
  double lead_margin = 0;

  const StateDecl* find_state(const std::string& name) const;
};

inline constexpr const char* kGlobalStateName = "GlobalState";

}  // namespace dubravka::dialogue
