// Robust matching (issue 18): retrieval over examples, patterns and synonyms when only a broad pattern
// matches; the state and topic limit it; check warnings for misrouted examples; the corpus typed.
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <set>

#include "dubravka/core/diagnostic.hpp"
#include "dubravka/dialogue/evaluation.hpp"
#include "test_support.hpp"

namespace dubravka::dialogue::testing {
namespace {

// Tiny scripts share few words, so their confidences are lower than the tour's: a lower threshold.
const std::string kCatchAll = R"(<d:match threshold="0.3"/>
    <category d:id="clarify"><pattern>*</pattern><template>pardon?</template></category>)";

TEST(RobustMatching, ExamplesRouteFreePhrasingsToTheirCategory) {
  Harness h(aiml(kCatchAll + R"(
    <category d:id="walls.entrance"><pattern>WHERE IS THE ENTRANCE TO THE WALLS</pattern>
      <d:example>how can I get up on the walls</d:example><template>inside the Pile Gate</template></category>
    <category d:id="walls.length"><pattern>HOW LONG ARE THE WALLS</pattern><template>two kilometres</template></category>)"));
  EXPECT_EQ(h.say("could you tell me how I get up on the city walls"), "inside the Pile Gate");
  EXPECT_EQ(h.say("um the length of the walls how long"), "two kilometres");
  // Nothing known: the catch-all clarifies instead of guessing.
  EXPECT_EQ(h.say("where is a good pizza place"), "pardon?");
}

// Spoken input may carry the recognizer's other readings (best first): when the engine does not
// understand the best one, it takes the one it understands most surely; a reading it understands
// stands, and a reading that a pattern holds only through its wildcard ("pardon *") counts for little.
TEST(RobustMatching, TheEngineTakesTheReadingItUnderstandsAmongTheRecognizers) {
  Harness h(aiml(kCatchAll + R"(
    <category><pattern>PARDON *</pattern><template>I said it</template></category>
    <category d:id="walls.height"><pattern>HOW HIGH ARE THE WALLS</pattern><d:example>are the walls high</d:example><template>25 metres</template></category>
    <category d:id="walls.length"><pattern>HOW LONG ARE THE WALLS</pattern><template>two kilometres</template></category>)"));
  auto say = [&](const std::string& text, std::vector<std::string> alternatives) {
    InputEvent e;
    e.kind = EventKind::Speech;
    e.area = "left";
    e.text = text;
    e.alternatives = std::move(alternatives);
    auto outs = h.engine().handle(e);
    return outs.empty() ? std::string() : outs.back().utterance.text;
  };
  EXPECT_EQ(say("are the walls really car i", {}), "pardon?");
  EXPECT_EQ(say("are the walls really car i", {"pardon walls really hi", "are the walls really high"}), "25 metres");
  EXPECT_EQ(say("how long are the walls", {"are the walls really high"}), "two kilometres") << "the best reading is understood";
  EXPECT_EQ(say("and the car i", {"and car i"}), "pardon?") << "no reading understood: the catch-all asks";
}

// eval-dialogue --without-own-examples: a question that is an example word for word (as normalised
// input) is asked of the script without that example, so only the rest of the script can answer it.
TEST(RobustMatching, WithoutItsOwnExampleAQuestionIsAnsweredByTheRestOfTheScript) {
  auto load = parse_script(aiml(kCatchAll + R"(
    <category d:id="tower.height"><pattern>HOW HIGH IS THE TOWER</pattern><d:example>What is the height of the clock?</d:example><template>31 metres</template></category>
    <category d:id="walls.length"><pattern>HOW LONG ARE THE WALLS</pattern><template>two kilometres</template></category>)"),
                           "inline.aiml");
  ASSERT_TRUE(load.usable());
  const std::vector<CorpusQuestion> corpus = {{"what is the height of the clock", "tower.height", "author", 1},
                                              {"how high is the tower", "tower.height", "author", 2}};
  const auto plain = evaluate(load.script, corpus);
  const auto without = evaluate_without_own_examples(load.script, corpus);
  ASSERT_EQ(plain.judged.size(), 2u);
  ASSERT_EQ(without.judged.size(), 2u);
  EXPECT_EQ(plain.judged[0].verdict, Verdict::Appropriate) << "its example answers it";
  EXPECT_EQ(without.judged[0].verdict, Verdict::Clarification) << without.judged[0].reply;
  EXPECT_EQ(without.judged[1].verdict, Verdict::Appropriate) << "its pattern still answers it";
  EXPECT_EQ(plain.judged[0].answer_ids, std::vector<std::string>{"tower.height"});
}

// eval-dialogue --examples: the script's own examples as a corpus, those of the categories that a
// question asked after the greeting can reach without a <that> or <topic>.
TEST(RobustMatching, TheScriptsExamplesAreACorpusOfTheirCategories) {
  auto load = parse_script(aiml(kCatchAll + R"(
    <category d:id="tower.height"><pattern>HOW HIGH IS THE TOWER</pattern><d:example>how tall is the tower</d:example>
      <d:example>what is the height of the clock</d:example><template>31 metres</template></category>
    <category><pattern>ANY</pattern><d:example>no id, no target</d:example><template>yes</template></category>
    <topic name="TOWER"><category d:id="tower.built"><pattern>WHEN</pattern><d:example>and when was it</d:example><template>1444</template></category></topic>
    <d:state name="Choice"><category d:id="choice"><pattern>THAT ONE</pattern><d:example>the first one</d:example><template>ok</template></category></d:state>)"),
                           "inline.aiml");
  ASSERT_TRUE(load.usable());
  const auto corpus = examples_as_corpus(*load.script);
  ASSERT_EQ(corpus.size(), 2u);
  EXPECT_EQ(corpus[0].question, "how tall is the tower");
  EXPECT_EQ(corpus[1].question, "what is the height of the clock");
  EXPECT_EQ(corpus[1].target, "tower.height");
  EXPECT_EQ(corpus[1].split, "author");
  EXPECT_EQ(corpus[1].line, 5);
}

TEST(RobustMatching, SynonymsAndStemmingJoinDifferentWords) {
  std::string script = aiml(kCatchAll + R"(
    <d:synonyms>cable car, gondola</d:synonyms>
    <category d:id="cablecar.ticket"><pattern>CABLE CAR TICKET</pattern><template>27 euros</template></category>
    <category d:id="walls.ticket"><pattern>WALLS TICKET</pattern><template>40 euros</template></category>)");
  Harness h(script);
  EXPECT_EQ(h.say("a ticket for the gondola please"), "27 euros");
  EXPECT_EQ(h.say("two tickets for the wall"), "40 euros");
  // Without the synonym set the gondola is an unknown word.
  auto pos = script.find("<d:synonyms>");
  Harness plain(script.substr(0, pos) + script.substr(script.find("</d:synonyms>") + 13));
  EXPECT_EQ(plain.say("gondola tickets"), "pardon?");
}

// A synonym phrase is matched on the words as said, stop words included: "how long does the" is
// four words, not "how long", so a length question is not read as one about a duration.
TEST(RobustMatching, SynonymPhrasesKeepTheirStopWords) {
  Harness h(aiml(kCatchAll + R"(
    <d:synonyms>duration, how long does the</d:synonyms>
    <category d:id="walls.length"><pattern>HOW LONG ARE THE WALLS</pattern><template>two kilometres</template></category>
    <category d:id="walls.walktime"><pattern>WALK TIME</pattern><d:example>how long does the walk take</d:example>
      <d:example>how long does the tour last</d:example><template>two hours</template></category>)"));
  EXPECT_EQ(h.say("how long is the bridge"), "two kilometres");
  EXPECT_EQ(h.say("how long does the visit take"), "two hours");
}

// At each word the longest phrase of any set is taken: "opening hours" is one term ("open"), and its
// "hours" no longer points to the category that speaks of hours of walking.
TEST(RobustMatching, TheLongestSynonymPhraseIsTaken) {
  Harness h(aiml(kCatchAll + R"(
    <d:synonyms>open, opening hours</d:synonyms>
    <category d:id="hours"><pattern>WHEN DO THE SIGHTS OPEN</pattern><template>nine to five</template></category>
    <category d:id="walls.walktime"><pattern>WALK TIME</pattern><d:example>how many hours on the walls</d:example>
      <d:example>hours needed for the walls</d:example><template>two hours</template></category>)"));
  EXPECT_EQ(h.say("what are the opening hours please"), "nine to five");
}

// The words of a question go together: a category with one example that holds them beats one whose
// many examples hold them one at a time.
TEST(RobustMatching, OneTextHoldingTheWordsTogetherBeatsManyHoldingThemApart) {
  Harness h(aiml(kCatchAll + R"(
    <category d:id="fountain"><pattern>WHERE IS THE FOUNTAIN</pattern><d:example>where is the well</d:example>
      <d:example>the walls are old</d:example><d:example>the walls are high</d:example><template>the fountain</template></category>
    <category d:id="walls.entrance"><pattern>WHERE ARE THE WALLS</pattern><template>the entrance</template></category>)"));
  EXPECT_EQ(h.say("so the walls where"), "the entrance");
}

TEST(RobustMatching, OnlyCategoriesOfTheCurrentStateAndTopic) {
  Harness h(aiml(kCatchAll + R"(
    <d:state name="Start"><category><pattern>GO</pattern><template><d:goto state="Other"/>gone</template></category>
      <category d:id="start.only"><pattern>LOCAL FOUNTAIN QUESTION</pattern><d:example>tell me about the fountain</d:example><template>fountain here</template></category></d:state>
    <d:state name="Other"><category><pattern>NOTHING</pattern><template>nothing</template></category></d:state>
    <topic name="WALLS"><category d:id="walls.topic"><pattern>TOWER HEIGHT</pattern><template>tower</template></category></topic>)"));
  EXPECT_EQ(h.say("tell me about the fountain"), "fountain here");
  EXPECT_EQ(h.say("how high is the tower"), "pardon?");  // its topic is not current
  h.say("go");
  EXPECT_EQ(h.say("tell me about the fountain"), "pardon?");  // its state is not current
}

TEST(RobustMatching, AConfidentRetrievalOverridesAFallbackPattern) {
  Harness h(aiml(kCatchAll + R"(
    <category d:fallback="true"><pattern>* WALLS</pattern><template>two kilometres</template></category>
    <category d:id="walls.entrance"><pattern>WALLS ENTRANCE</pattern><d:example>where do I go up onto the walls</d:example><template>Pile Gate</template></category>
    <category d:id="walls.height"><pattern>HOW HIGH ARE THE WALLS</pattern><template>25 metres</template></category>)"));
  EXPECT_EQ(h.say("where can I go up onto the walls"), "Pile Gate");
  // A word only the broad pattern has: it answers.
  Harness alone(aiml(kCatchAll + R"(
    <category d:fallback="true"><pattern>* WALLS</pattern><template>two kilometres</template></category>
    <category d:id="cablecar"><pattern>CABLE CAR</pattern><template>four minutes</template></category>)"));
  EXPECT_EQ(alone.say("those walls"), "two kilometres");
}

TEST(RobustMatching, AQuestionThatNamesNothingIsNotGuessed) {
  Harness h(aiml(kCatchAll + R"(
    <category d:id="walls.ticket"><pattern>WALLS TICKET</pattern><d:example>how much is the ticket for the walls</d:example><template>40 euros</template></category>)"));
  EXPECT_EQ(h.say("how much"), "pardon?");
  EXPECT_EQ(h.say("how much for the walls"), "40 euros");
}

TEST(RobustMatching, OutputsCarryTheAnswerIdsAndTheConfidence) {
  Harness h(aiml(kCatchAll + R"(
    <category d:id="walls.length"><pattern>HOW LONG ARE THE WALLS</pattern><template>two kilometres</template></category>
    <category><pattern>WALL LENGTH</pattern><template><srai>HOW LONG ARE THE WALLS</srai></template></category>)"));
  auto direct = h.send(EventKind::Speech, "left", "wall length");
  ASSERT_EQ(direct.size(), 1u);
  EXPECT_EQ(direct[0].answer_ids, std::vector<std::string>{"walls.length"});
  EXPECT_FALSE(direct[0].confidence);
  auto retrieved = h.send(EventKind::Speech, "left", "the length of the walls");
  ASSERT_EQ(retrieved.size(), 1u);
  EXPECT_EQ(retrieved[0].answer_ids, std::vector<std::string>{"walls.length"});
  ASSERT_TRUE(retrieved[0].confidence);
  EXPECT_GT(*retrieved[0].confidence, 0.5);
}

TEST(RobustMatching, CheckWarnsAboutAnExampleRoutedElsewhere) {
  auto problems = problems_of(aiml(kCatchAll + R"(
    <category d:id="cablecar.ticket"><pattern>CABLE CAR TICKET</pattern><d:example>where is the cable car</d:example><template>27 euros</template></category>
    <category d:id="cablecar.station"><pattern>WHERE IS THE CABLE CAR</pattern><template>above the Buža Gate</template></category>)"));
  EXPECT_NE(problems.find("bad.aiml:4:"), std::string::npos) << problems;
  EXPECT_NE(problems.find("the example \"where is the cable car\" would not reach 'cablecar.ticket' at line 4: the engine answers it "
                          "with 'cablecar.station' at line 5"), std::string::npos) << problems;
  EXPECT_NE(problems.find("warning"), std::string::npos) << problems;
}

TEST(RobustMatching, BadAdditionsAreErrorsWithTheirLine) {
  auto problems = problems_of(aiml(R"(
    <d:match threshold="2"/>
    <d:synonyms>lonely</d:synonyms>
    <category d:id="two words"><pattern>HI</pattern><d:example> </d:example><template>hi</template></category>)"));
  EXPECT_NE(problems.find("bad.aiml:3:"), std::string::npos) << problems;
  EXPECT_NE(problems.find("threshold> needs a number from 0 to 1"), std::string::npos) << problems;
  EXPECT_NE(problems.find("bad.aiml:4:"), std::string::npos) << problems;
  EXPECT_NE(problems.find("d:id needs one word"), std::string::npos) << problems;
  EXPECT_NE(problems.find("empty <d:example>"), std::string::npos) << problems;
}

// The tour script on the corpus, typed: every second question, deterministic; the figures for the
// whole corpus come from `dubravka eval-dialogue`. The floors are what the script reaches today on this
// subset (author 98.7 % appropriate, 0 wrong; held out 86.7 % appropriate, 4.8 % wrong, one out-of-scope
// question answered as a tour topic), held against a regression. Issue 18's targets (held out 90 % and
// 5 %, out of scope never answered as a topic) are the goal; the held-out "at most one" is not it.
TEST(RobustMatching, TheTourAnswersTheCorpusSubset) {
  auto load = load_script(DUBRAVKA_SCRIPTS_DIR "/dubrovnik.aiml");
  ASSERT_TRUE(load.usable());
  for (auto& p : load.problems) ADD_FAILURE() << "dubravka check: " << p.to_string();
  auto corpus = read_corpus(DUBRAVKA_CORPUS);
  ASSERT_GE(corpus.size(), 300u);
  std::vector<CorpusQuestion> subset;
  for (std::size_t i = 0; i < corpus.size(); i += 2) subset.push_back(corpus[i]);
  auto eval = evaluate(load.script, subset);
  struct Floor {
    const char* half;
    double appropriate, wrong;
    int out_as_topic;
  };
  for (auto f : {Floor{"author", 95, 3, 0}, Floor{"heldout", 85, 5, 1}}) {
    SCOPED_TRACE(f.half);
    auto in = eval.rates(f.half, false), out = eval.rates(f.half, true);
    ASSERT_GT(in.total, 0);
    ASSERT_GT(out.total, 0);
    EXPECT_GE(in.share(in.appropriate), f.appropriate);
    EXPECT_LE(in.share(in.wrong), f.wrong);
    EXPECT_GE(out.share(out.appropriate + out.clarification), 90);
    EXPECT_LE(out.wrong, f.out_as_topic);
  }
}

// Out-of-scope questions that share a tour word ("a pharmacy open tonight", "a taxi to the walls"):
// typed9b's tuning set, asked without any example that is the question. The classifier's share of
// the confidence counts only the words some category knows, and a keyword pattern gives way to a
// confident decline; before, 7 of 83 were answered as a tour topic (8.4 %), now 3 (3.6 %).
TEST(RobustMatching, OutOfScopeQuestionsSharingTourWordsAreRarelyTakenForATopic) {
  auto load = load_script(DUBRAVKA_SCRIPTS_DIR "/dubrovnik.aiml");
  ASSERT_TRUE(load.usable());
  auto corpus = read_corpus(DUBRAVKA_OUT_OF_SCOPE);
  ASSERT_GE(corpus.size(), 80u);
  auto out = evaluate_without_own_examples(load.script, corpus).rates("author", true);
  ASSERT_EQ(out.total, static_cast<int>(corpus.size()));
  EXPECT_LE(out.wrong, 3);
  EXPECT_GE(out.share(out.appropriate + out.clarification), 95);
}

// match10: a tour answer only a little surer than a decline asks again (<d:match decline-margin>):
// "is there a pharmacy open tonight" and "can I pay with euros here" were answered as topics (3 of
// the 83 without the margin, 1 with it), and no in-scope question of the authoring half is lost.
TEST(RobustMatching, ATourAnswerNearADeclineAsksAgain) {
  auto load = load_script(DUBRAVKA_SCRIPTS_DIR "/dubrovnik.aiml");
  ASSERT_TRUE(load.usable());
  auto out = evaluate_without_own_examples(load.script, read_corpus(DUBRAVKA_OUT_OF_SCOPE)).rates("author", true);
  EXPECT_LE(out.wrong, 1);
  std::vector<CorpusQuestion> author;
  for (auto& q : read_corpus(DUBRAVKA_CORPUS))
    if (q.split == "author") author.push_back(q);
  auto in = evaluate_without_own_examples(load.script, author).rates("author", false);
  EXPECT_GE(in.share(in.appropriate), 97.5);
}

// match11: a tour answer to a question less than half of whose weight the script knows loses
// confidence (<d:match known-floor>): "a museum of modern art open late" got the sights' opening hours
// (0.46), the one question of typed9b's out-of-scope set still answered as a topic. A question in the
// script's own words is answered as before.
TEST(RobustMatching, AQuestionMostlyOfWordsNoAnswerKnowsIsNoTopic) {
  auto load = load_script(DUBRAVKA_SCRIPTS_DIR "/dubrovnik.aiml");
  ASSERT_TRUE(load.usable());
  auto out = ask(load.script, {"is there a museum of modern art open late", "decline", "author", 0});
  EXPECT_NE(out.verdict, Verdict::Wrong) << out.reply;
  auto in = ask(load.script, {"are the museums open in the evening", "hours", "author", 0});
  EXPECT_EQ(in.verdict, Verdict::Appropriate) << in.reply;
}

// match12: an answer barely surer than another (<d:match lead-margin>) is a coin toss: the catch-all
// asks again. The same question is answered without the margin, and a clear lead still answers.
TEST(RobustMatching, AnAnswerBarelySurerThanAnotherAsksAgain) {
  const std::string two = R"(
    <category d:id="gate"><pattern>TELL ME ABOUT THE GATE</pattern><template>the Pile Gate</template></category>
    <category d:id="gate.tower"><pattern>TELL ME ABOUT THE GATE TOWER</pattern><template>the tower</template></category>
    <category d:id="clarify"><pattern>*</pattern><template>pardon?</template></category>)";
  Harness plain(aiml(R"(<d:match threshold="0.3"/>)" + two));
  Harness margin(aiml(R"(<d:match threshold="0.3" lead-margin="0.2"/>)" + two));
  // "gate" is in both: the shorter text is ahead, but only just.
  EXPECT_EQ(plain.say("the gate"), "the Pile Gate");
  EXPECT_EQ(margin.say("the gate"), "pardon?");
  EXPECT_EQ(margin.say("about the gate tower"), "the tower") << "a clear lead still answers";
}

// The held-out half only measures: none of its questions may stand in the script as an example (80
// did, word for word, so the typed "held out" figure partly measured memory).
TEST(RobustMatching, NoHeldOutQuestionIsAnExampleOfTheScript) {
  auto plain = [](const std::string& text) {
    std::string out, word;
    for (char ch : text + " ") {
      if (std::isalnum(static_cast<unsigned char>(ch)) || ch == '\'') {
        word += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
      } else if (!word.empty()) {
        out += (out.empty() ? "" : " ") + word;
        word.clear();
      }
    }
    return out;
  };
  std::set<std::string> held_out;
  for (const auto& q : read_corpus(DUBRAVKA_CORPUS))
    if (q.split == "heldout") held_out.insert(plain(q.question));
  ASSERT_GT(held_out.size(), 100u);
  std::ifstream in(DUBRAVKA_SCRIPTS_DIR "/dubrovnik.aiml");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::regex example("<d:example>([^<]*)</d:example>");
  int examples = 0;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), example); it != std::sregex_iterator(); ++it) {
    ++examples;
    EXPECT_FALSE(held_out.count(plain((*it)[1].str()))) << "example '" << (*it)[1].str() << "' is a held-out question";
  }
  EXPECT_GT(examples, 300);
}

TEST(RobustMatching, ThankYouGoodbyeGetsAFarewell) {
  auto load = load_script(DUBRAVKA_SCRIPTS_DIR "/dubrovnik.aiml");
  ASSERT_TRUE(load.usable());
  auto j = ask(load.script, {"thank you goodbye", "farewell", "author", 0});
  EXPECT_EQ(j.verdict, Verdict::Appropriate) << j.reply;
  EXPECT_NE(j.reply.find("Goodbye"), std::string::npos) << j.reply;
}

TEST(RobustMatching, CorpusErrorsNameTheLine) {
  auto dir = std::filesystem::temp_directory_path() / "dubravka_corpus_test";
  std::filesystem::create_directories(dir);
  auto file = dir / "bad.tsv";
  {
    std::ofstream out(file);
    out << "question\ttarget\tsplit\nhow long are the walls\twalls.length\tauthor\nno tabs here\nx\ty\tsometimes\n";
  }
  try {
    read_corpus(file);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    ASSERT_EQ(e.diagnostics().size(), 2u);
    EXPECT_EQ(e.diagnostics()[0].line, 3);
    EXPECT_EQ(e.diagnostics()[1].line, 4);
    EXPECT_NE(e.diagnostics()[1].reason.find("'author' or 'heldout'"), std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace dubravka::dialogue::testing
