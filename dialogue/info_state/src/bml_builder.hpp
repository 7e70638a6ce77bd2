#pragma once
// Turns an utterance into a BML 1.0 block. The author's own BML (d:bml) is used when given, with
// {addressee}, {speaker} and {sentenceN} (the Nth sentence's start) filled in; otherwise rules add gaze
// at the addressee, a wave on greetings, a nod on affirmations and beats on stressed words.
#include <string>

#include "dubravka/core/behaviour_messages.hpp"

namespace dubravka::dialogue {

struct BmlSpec {
  std::string id;           // block id, e.g. "bml3"
  std::string text;         // what to say ("" for a purely nonverbal block)
  std::string addressee;    // "left", "right" or "both"
  BmlPriority priority = BmlPriority::Normal;
  std::string author_bml;   // d:bml contents; the speech is "speech1", {addressee} the addressee
  std::string speaker;      // the area whose speech this answers ("" when no one spoke): {speaker}
};

std::string build_bml(const BmlSpec& spec);

// The realizer's named gaze target for a user area ("user.left", "user.right").
std::string gaze_target(const std::string& area);

}  // namespace dubravka::dialogue
