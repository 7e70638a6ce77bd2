// espeak-ng is one engine per process, used by the agent's speech (realizer) and by the recognizer's
// pronunciation guesser (asr). Each test is its own process (ctest), so the order below is the
// kiosk's: the agent speaks first, then a new grammar makes the recognizer guess a word.
#include <gtest/gtest.h>

#include "dubravka/asr/pronunciation.hpp"
#include "dubravka/realizer/speech/tts.hpp"

namespace {

using dubravka::asr::guess_pronunciation;
using dubravka::realizer::speech::Synthesis;
using dubravka::realizer::speech::Tts;
using dubravka::realizer::speech::Voice;

const char* kLine = "And you, is this your first time in Dubrovnik too?";

TEST(SharedEspeak, GuessingAPronunciationLeavesTheAgentsVoiceAlone) {
  Tts& tts = Tts::instance();
  ASSERT_TRUE(tts.available()) << tts.init_error();
  const Voice agent;  // en+f3
  const Synthesis before = tts.say(kLine, agent);
  ASSERT_FALSE(before.samples.empty());
  // A word outside the dictionary, as the script's example questions bring in mid-session: the
  // guesser used to initialise espeak-ng again (losing the phoneme events) and set en-us, and the
  // agent went on speaking with that voice and other timing.
  ASSERT_FALSE(guess_pronunciation("lovrijenac").empty());
  const Synthesis after = tts.say(kLine, agent);
  EXPECT_EQ(after.voice, agent);
  // espeak-ng does not repeat itself to the sample (a few samples differ from one call to the next):
  // timing within 10 ms (6 ms seen); the voice change moved words by 15-60 ms, the end by 37 ms.
  EXPECT_NEAR(before.duration(), after.duration(), 0.010);
  ASSERT_EQ(before.words.size(), after.words.size());
  for (std::size_t i = 0; i < before.words.size(); ++i) EXPECT_NEAR(before.words[i].start, after.words[i].start, 0.010) << before.words[i].text;
}

TEST(SharedEspeak, GuessesAreEnUsWhateverVoiceTheAgentLastUsed) {
  const std::string first = guess_pronunciation("tomato");
  ASSERT_FALSE(first.empty());
  Voice british;
  british.name = "en-gb";
  ASSERT_FALSE(Tts::instance().say("tomato", british).samples.empty());
  EXPECT_EQ(guess_pronunciation("tomato"), first);
}

}  // namespace
