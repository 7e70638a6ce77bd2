// `dubravka asr` as a user runs it: JSON lines for the bus messages, clear messages for bad input.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "dubravka/asr/audio.hpp"
#include "speech_corpus.hpp"

using namespace dubravka;
using namespace dubravka::asr;
using namespace dubravka::asr::testing;

namespace {

struct Result {
  int status = -1;
  std::string out, err;
};

Result run(const std::string& args, const std::string& subcommand = "asr") {
  Result r;
  const std::string err_file = (std::filesystem::temp_directory_path() / ("dubravka_asr_cli_" + std::to_string(::getpid()) + ".err")).string();
  const std::string command = std::string(DUBRAVKA_DUBRAVKA_EXE) + " " + subcommand + " " + args + " 2>" + err_file;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  while (std::size_t n = fread(buf.data(), 1, buf.size(), pipe)) r.out.append(buf.data(), n);
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.err = read_text(err_file);
  std::filesystem::remove(err_file);
  return r;
}

std::vector<nlohmann::json> lines(const std::string& out) {
  std::vector<nlohmann::json> v;
  std::istringstream in(out);
  std::string l;
  while (std::getline(in, l)) v.push_back(nlohmann::json::parse(l));  // every line is JSON
  return v;
}

struct Files {
  std::filesystem::path dir;
  Files() {
    dir = std::filesystem::temp_directory_path() / ("dubravka_asr_cli_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
  }
  ~Files() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
  std::string path(const std::string& name) const { return (dir / name).string(); }
};

const char* kGrammar = "#JSGF V1.0;\ngrammar tour;\npublic <s> = how high are the walls | who is saint blaise | yes | no;\n";

}  // namespace

TEST(AsrCli, TwoMicrophonesAsJsonLines) {
  Files f;
  std::ofstream(f.path("g.jsgf")) << kGrammar;
  Samples a = pad(trim(speak("how high are the walls", {"en-us", 150, 50})), 0.8, 0.5);
  Samples b = pad(trim(speak("who is saint blaise", {"en-us+f3", 160, 60})), 0.5, 1.0);
  Samples left = a, right(a.size(), 0);
  left.resize(a.size() + b.size(), 0);
  right.insert(right.end(), b.begin(), b.end());
  save_wav(f.path("left.wav"), {16000, add_noise(mix(left, right, -12, 0.002), 35, 1)});
  // The right file at 44.1 kHz stereo: resampled and mixed down.
  Samples r = resample(add_noise(mix(right, left, -12, 0.002), 35, 2), 16000, 44100);
  {
    PcmAudio st;
    st.sample_rate = 44100;
    for (auto s : r) {
      st.samples.push_back(s);
    }
    save_wav(f.path("right.wav"), st);
  }
  const Result res = run("--wav " + f.path("left.wav") + " --wav2 " + f.path("right.wav") + " --grammar " + f.path("g.jsgf"));
  ASSERT_EQ(res.status, 0) << res.err << res.out;
  auto msgs = lines(res.out);
  std::vector<std::pair<std::string, std::string>> said;
  int activity = 0, status = 0;
  for (auto& m : msgs) {
    if (m["type"] == "input.speech.recognized") said.emplace_back(m["payload"]["area"], m["payload"]["text"]);
    if (m["type"] == "input.speech.activity") ++activity;
    if (m["type"] == "input.source.status") ++status;
    EXPECT_TRUE(m.contains("origin_ns") && m.contains("source") && m.contains("seq"));
  }
  std::sort(said.begin(), said.end());
  ASSERT_EQ(said.size(), 2u) << res.out;
  EXPECT_EQ(said[0], (std::pair<std::string, std::string>{"left", "how high are the walls"}));
  EXPECT_EQ(said[1], (std::pair<std::string, std::string>{"right", "who is saint blaise"}));
  EXPECT_EQ(activity, 4);
  EXPECT_EQ(status, 4);  // started and ended, each file
}

TEST(AsrCli, BadInputIsNamedClearly) {
  Files f;
  std::ofstream(f.path("g.jsgf")) << kGrammar;
  std::ofstream(f.path("bad.jsgf")) << "#JSGF V1.0;\ngrammar b;\npublic <s> = how high <are;\n";
  std::ofstream(f.path("noise.wav")) << "RIFF....WAVEfmt this is not audio at all";
  save_wav(f.path("ok.wav"), {16000, Samples(16000, 0)});
  {
    const Result r = run("--wav /nonexistent/left.wav --grammar " + f.path("g.jsgf"));
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("/nonexistent/left.wav: no such file"), std::string::npos) << r.err;
  }
  {
    const Result r = run("--wav " + f.path("noise.wav") + " --grammar " + f.path("g.jsgf"));
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("noise.wav: not a readable audio file"), std::string::npos) << r.err;
  }
  {
    const Result r = run("--wav " + f.path("ok.wav") + " --grammar " + f.path("bad.jsgf"));
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("bad.jsgf:3:"), std::string::npos) << r.err;
  }
  {
    const Result r = run("--wav " + f.path("ok.wav") + " --grammar /nonexistent.jsgf");
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("cannot read the grammar"), std::string::npos) << r.err;
  }
  {
    const Result r = run("--grammar " + f.path("g.jsgf"));
    EXPECT_EQ(r.status, 2);
  }
  {
    const Result r = run("--wav " + f.path("ok.wav") + " --grammar " + f.path("g.jsgf"));
    EXPECT_EQ(r.status, 0) << r.err;  // silence: nothing said, nothing printed but the file's status
  }
}

TEST(AsrCli, AMissingDeviceIsReportedAndRetried) {
  Files f;
  std::ofstream(f.path("g.jsgf")) << kGrammar;
  const Result r = run("--device 'no such microphone 8a1f' --seconds 1.5 --grammar " + f.path("g.jsgf"));
  EXPECT_EQ(r.status, 1);
  auto msgs = lines(r.out);
  ASSERT_GE(msgs.size(), 1u) << r.err;
  EXPECT_EQ(msgs[0]["type"], "input.source.status");
  EXPECT_EQ(msgs[0]["payload"]["state"], "failed");
  EXPECT_NE(r.err.find("retrying"), std::string::npos) << r.err;
}

TEST(AsrCli, ScriptAndStateListenAsTheKioskDoes) {
  Files f;
  const std::string script = std::string(DUBRAVKA_TEST_DATA) + "/../../scripts/dubrovnik.aiml";
  save_wav(f.path("q.wav"), {16000, pad_in_noise(trim(speak("how long are the walls", {"en-us", 150, 50})), 0.6, 0.8, 30, 7)});
  auto r = run("--wav " + f.path("q.wav") + " --script " + script + " --state Tour");
  ASSERT_EQ(r.status, 0) << r.err;
  int recognized = 0;
  for (auto& j : lines(r.out))
    if (j["type"] == "input.speech.recognized") {
      ++recognized;
      EXPECT_EQ(j["payload"]["text"], "how long are the walls");
      EXPECT_EQ(j["payload"]["grammar"], "Tour");
    }
  EXPECT_EQ(recognized, 1) << r.out;
  // with context: the visitor said yes to "first time?", the tour began
  r = run("--wav " + f.path("q.wav") + " --script " + script + " --state Tour --after \"left: yes\"");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("how long are the walls"), std::string::npos);
  r = run("--wav " + f.path("q.wav") + " --script " + script + " --state Elsewhere");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no state 'Elsewhere'"), std::string::npos) << r.err;
  r = run("--wav " + f.path("q.wav") + " --script " + script + " --state Choice --after \"left: yes\"");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("in state 'Tour', not 'Choice'"), std::string::npos) << r.err;
  r = run("--wav " + f.path("q.wav") + " --state Tour");
  EXPECT_EQ(r.status, 2) << "--state needs --script";
}

// The spoken evaluation hears each question the same whatever came before it: espeak-ng carries
// synthesis state from one utterance to the next (before: "hello" asked again after two other
// questions came out 7 samples longer and was scored differently).
TEST(AsrCli, TheSpokenEvaluationDoesNotDependOnTheQuestionsOrder) {
  Files f;
  const std::string script = std::string(DUBRAVKA_TEST_DATA) + "/../../scripts/dubrovnik.aiml";
  {
    std::ofstream out(f.path("corpus.tsv"));
    for (const char* q : {"hello", "thanks a lot", "goodbye", "hello"}) out << q << "\tgreeting\tauthor\n";
  }
  auto r = run("--spoken --voices en-us --decisions --script " + script + " --corpus " + f.path("corpus.tsv"), "eval-dialogue");
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<std::string> heard;  // per question asked: its "heard" line and the passes' scores under it
  std::istringstream in(r.out);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("heard ", 0) == 0) heard.push_back(line + "\n");
    else if (line.rfind("    ", 0) == 0 && !heard.empty()) heard.back() += line + "\n";
  }
  ASSERT_EQ(heard.size(), 4u) << r.out;
  EXPECT_NE(heard[0].find(" | "), std::string::npos) << "the passes' scores are listed: " << heard[0];
  EXPECT_EQ(heard[0], heard[3]) << "the same question first and after three others";
}

// --spoken --without-own-examples: the recognizer's language model is built without the question's
// own d:example too (before, the state's recognition came from the script file, so the model had
// learnt the question word for word and the authoring half's spoken figure measured memory).
TEST(AsrCli, TheSpokenEvaluationWithoutOwnExamplesLeavesThemOutOfTheLanguageModel) {
  Files f;
  const std::string script = std::string(DUBRAVKA_TEST_DATA) + "/../../scripts/dubrovnik.aiml";
  {
    std::ofstream out(f.path("corpus.tsv"));
    out << "what do you think of the president\tdecline\tauthor\n";  // an example, the script's one "president"
  }
  auto model_has = [&](const std::string& flags) {
    const std::string dump = f.path("lm.arpa");
    std::filesystem::remove(dump);
    auto r = run("--spoken --voices en-us --quiet " + flags + " --script " + script + " --corpus " + f.path("corpus.tsv"), "eval-dialogue");
    EXPECT_EQ(r.status, 0) << r.err;
    return read_text(dump).find(" the president\n") != std::string::npos;
  };
  ::setenv("DUBRAVKA_ASR_LM_DUMP", f.path("lm.arpa").c_str(), 1);
  EXPECT_TRUE(model_has("")) << "the example's bigram is in the model";
  EXPECT_FALSE(model_has("--without-own-examples"));
  ::unsetenv("DUBRAVKA_ASR_LM_DUMP");
}
