// The JSGF reader: what the dialogue sends must be checked, listed and simplified before pocketsphinx
// sees it, and a bad grammar must be named precisely.
#include <gtest/gtest.h>

#include <stdexcept>

#include "dubravka/asr/jsgf.hpp"
#include "dubravka/asr/recognizer.hpp"
#include "dubravka/core/diagnostic.hpp"
#include "speech_corpus.hpp"

using namespace dubravka;
using namespace dubravka::asr;

namespace {
std::vector<Diagnostic> problems(const std::string& text) {
  try {
    parse_jsgf(text, "g.jsgf");
  } catch (const InputError& e) {
    return e.diagnostics();
  }
  return {};
}
bool mentions(const std::vector<Diagnostic>& ds, const std::string& what, int line = 0) {
  for (auto& d : ds)
    if (d.reason.find(what) != std::string::npos && (line == 0 || d.line == line)) return true;
  return false;
}
}  // namespace

TEST(Jsgf, ParsesAndListsWords) {
  auto g = parse_jsgf("#JSGF V1.0;\ngrammar t;\n<w> = a | b;\npublic <r> = Hello <w>+ | yes;\n");
  EXPECT_EQ(g.words(), (std::set<std::string>{"a", "b", "hello", "yes"}));
  EXPECT_TRUE(g.has_repetition());
  auto c = g.closed();
  ASSERT_TRUE(c);
  EXPECT_EQ(c->to_text(), "#JSGF V1.0;\ngrammar t;\npublic <r> = yes;\n");
  EXPECT_EQ(g.bounded().to_text(), "#JSGF V1.0;\ngrammar t;\n<w> = a | b;\npublic <r> = hello <w> [ <w> ] | yes;\n");
}

TEST(Jsgf, OptionalsGroupsWeightsTagsAndComments) {
  auto g = parse_jsgf(
      "#JSGF V1.0 UTF-8 en;\n// a comment\ngrammar cards; /* block\ncomment */\n"
      "public <cards> = /2/ <card> | /0.5/ (<rank> <rank>) {pair};\n<card> = <rank> [ of ] <suit>;\n"
      "<suit> = clubs | hearts;\n<rank> = ace | \"two\" | king;\n");
  EXPECT_EQ(g.words(), (std::set<std::string>{"ace", "clubs", "hearts", "king", "of", "two"}));
  EXPECT_FALSE(g.has_repetition());
  const std::string text = g.to_text();
  EXPECT_NE(text.find("/2/ <card> | /0.5/ <rank> <rank>"), std::string::npos) << text;
  EXPECT_NE(text.find("<card> = <rank> [ of ] <suit>;"), std::string::npos) << text;
  // Parsing its own output gives the same grammar.
  EXPECT_EQ(parse_jsgf(text).to_text(), text);
}

TEST(Jsgf, TheDialoguesGrammarsAreRead) {
  for (const auto& text : {asr::testing::tour_grammar(), asr::testing::firsttime_grammar()}) {
    ASSERT_FALSE(text.empty());
    auto g = parse_jsgf(text, "tour");
    EXPECT_TRUE(g.has_repetition());
    EXPECT_TRUE(g.words().count("dubrovnik"));
    auto c = g.closed();
    ASSERT_TRUE(c);
    EXPECT_EQ(c->to_text().find("<word>"), std::string::npos);  // the closed part has no word loop
    EXPECT_NE(c->to_text().find("how high are the walls"), std::string::npos);
    EXPECT_NO_THROW(parse_jsgf(g.bounded().to_text()));
  }
}

TEST(Jsgf, EveryProblemIsNamedWithItsPlace) {
  EXPECT_TRUE(mentions(problems("grammar g;\npublic <a> = x;\n"), "#JSGF", 1));
  EXPECT_TRUE(mentions(problems("#JSGF V1.0;\npublic <a> = x;\n"), "grammar NAME"));
  EXPECT_TRUE(mentions(problems("#JSGF V1.0;\ngrammar g;\npublic <a> = x\n"), "expected ';'"));
  EXPECT_TRUE(mentions(problems("#JSGF V1.0;\ngrammar g;\npublic <a> = x <b>;\n"), "<b> is used but not defined", 3));
  EXPECT_TRUE(mentions(problems("#JSGF V1.0;\ngrammar g;\npublic <a> = x;\n<a> = y;\n"), "defined twice", 4));
  EXPECT_TRUE(mentions(problems("#JSGF V1.0;\ngrammar g;\npublic <a> = x <a>;\n"), "refers to itself", 3));
  EXPECT_TRUE(mentions(problems("#JSGF V1.0;\ngrammar g;\n<a> = x;\n"), "no public rule"));
  EXPECT_TRUE(mentions(problems("#JSGF V1.0;\ngrammar g;\npublic <a> = ( x | y ;\n"), "expected ')'"));
  EXPECT_TRUE(mentions(problems("#JSGF V1.0;\ngrammar g;\npublic <a> = x | ;\n"), "expected a word"));
  EXPECT_TRUE(mentions(problems("#JSGF V1.0;\ngrammar g;\npublic <a> = /abc/ x;\n"), "not a non-negative number"));
  EXPECT_TRUE(mentions(problems("#JSGF V1.0;\ngrammar g;\nimport <x.*>;\npublic <a> = x;\n"), "'import' is not supported"));
  EXPECT_TRUE(mentions(problems("#JSGF V1.0;\ngrammar g;\npublic <a> = x; /* open"), "not closed"));
  EXPECT_TRUE(mentions(problems(std::string("#JSGF V1.0;\0", 12)), "NUL"));
  // Two problems, both reported.
  auto two = problems("#JSGF V1.0;\ngrammar g;\npublic <a> = <b>;\npublic <c> = <d>;\n");
  EXPECT_TRUE(mentions(two, "<b>", 3));
  EXPECT_TRUE(mentions(two, "<d>", 4));
  // Line and column.
  auto ds = problems("#JSGF V1.0;\ngrammar g;\npublic <a> = hello <nope>;\n");
  ASSERT_EQ(ds.size(), 1u);
  EXPECT_EQ(ds[0].line, 3);
  EXPECT_EQ(ds[0].column, 20);
  EXPECT_EQ(ds[0].to_string(), "g.jsgf:3:20: rule <nope> is used but not defined");
}

TEST(Jsgf, ClosedPartOfANestedGrammar) {
  auto g = parse_jsgf("#JSGF V1.0;\ngrammar g;\n<any> = <w>+;\n<w> = a | b;\npublic <s> = say <any> | say [<w>*] hi | <any>;\n");
  auto c = g.closed();
  ASSERT_TRUE(c);
  EXPECT_EQ(c->to_text(), "#JSGF V1.0;\ngrammar g;\npublic <s> = say hi;\n");
  EXPECT_FALSE(parse_jsgf("#JSGF V1.0;\ngrammar g;\npublic <s> = (a | b)+;\n").closed());
}

TEST(Keywords, ListsWithThresholdsAndComments) {
  auto k = parse_keywords("# tour keywords\nStradun\ncable car /1e-20/\n\n  walls  \n");
  ASSERT_EQ(k.size(), 3u);
  EXPECT_EQ(k[0].phrase, "stradun");
  EXPECT_EQ(k[1].phrase, "cable car");
  EXPECT_DOUBLE_EQ(k[1].threshold, 1e-20);
  EXPECT_EQ(k[2].phrase, "walls");
  try {
    parse_keywords("ok\ncable car /x/\nbad<word\n", "k.txt");
    FAIL();
  } catch (const InputError& e) {
    ASSERT_EQ(e.diagnostics().size(), 2u);
    EXPECT_EQ(e.diagnostics()[0].line, 2);
    EXPECT_EQ(e.diagnostics()[1].line, 3);
  }
}

// The recognizer's thresholds set by name (`--asr-option`): a typo is refused, not ignored.
TEST(RecognizerOptions, AreSetByNameAndBadItemsAreRefused) {
  RecognizerOptions o;
  set_recognizer_option(o, "closed_margin=-9");
  set_recognizer_option(o, "refuse_for_rejected=1");
  EXPECT_DOUBLE_EQ(o.closed_margin, -9.0);
  EXPECT_DOUBLE_EQ(o.refuse_for_rejected_lm, 1.0);
  for (const char* bad : {"closed_margn=-9", "closed_margin", "closed_margin=", "closed_margin=-9x", "=3"}) {
    try {
      set_recognizer_option(o, bad);
      ADD_FAILURE() << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
  EXPECT_DOUBLE_EQ(o.closed_margin, -9.0);
  set_recognizer_option(o, "lm_alternatives=3");  // the N-best readings, off by default
  EXPECT_DOUBLE_EQ(o.lm_alternatives, 3.0);
  set_recognizer_option(o, "noise_floor_db=0");  // the floor under digital silence, on by default
  EXPECT_DOUBLE_EQ(o.noise_floor_db, 0.0);
  set_recognizer_option(o, "sentence_pairs=0");  // a fixed sentence followed by another, on by default
  EXPECT_DOUBLE_EQ(o.sentence_pairs, 0.0);
  set_recognizer_option(o, "lm_plain_log_prob=0");  // plain English without an anchor word, on by default
  EXPECT_DOUBLE_EQ(o.lm_plain_log_prob, 0.0);
  set_recognizer_option(o, "lm_hesitation_prob=0");  // "um" in the language model, on by default
  EXPECT_DOUBLE_EQ(o.lm_hesitation_prob, 0.0);
  set_recognizer_option(o, "lm_max_wpf=-1");  // the language model's word exits a frame, 20 by default
  EXPECT_DOUBLE_EQ(o.lm_max_wpf, -1.0);
  EXPECT_EQ(recognizer_option_names().size(), 36u);
}
