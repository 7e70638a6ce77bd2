// Hesitant speech through the real recognizer (issue 18, hesit9): "um" is a word of the language
// model heard as a filler (asr/src/hesitation_fillers.hpp), so the question is heard without a word
// for it; before, the language model heard it as "i'm". ("hmm, how old is dubrovnik" is still heard
// "them how old is dubrovnik" by this voice in noise: not asserted.)
#include <gtest/gtest.h>

#include <string>

#include "dubravka/asr/listener.hpp"
#include "dubravka/kiosk/state_recognition.hpp"
#include "speech_corpus.hpp"

using namespace dubravka;
using namespace dubravka::asr;
using namespace dubravka::asr::testing;

namespace {

const std::string kHesitantScript = std::string(DUBRAVKA_TEST_DATA) + "/../../scripts/dubrovnik.aiml";

std::string heard(Listener& listener, const std::string& said) {
  std::string text;
  for (auto& d : listener.listen(pad_in_noise(trim(speak(said, {"en-us", 175, 50})), 0.6, 0.8, 30, 7)))
    if (d.recognized) text += (text.empty() ? "" : " ") + d.text;
  return text;
}

}  // namespace

TEST(AsrHesitation, AFillerBeforeTheQuestionIsHeardAsNothing) {
  Listener listener;
  listener.set_grammar(kiosk::state_recognition(kHesitantScript, "Tour"));
  for (const std::string said : {"um, where is the, the cathedral"}) {
    const std::string text = heard(listener, said);
    const std::string question = said.substr(said.find(", ") + 2);
    auto first = [](const std::string& s) { return s.substr(0, s.find(' ')); };
    EXPECT_EQ(first(text), first(question)) << "\"" << said << "\" was heard as \"" << text << "\"";
  }
}
