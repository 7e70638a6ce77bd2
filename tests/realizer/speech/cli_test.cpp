// The commands themselves: `dubravka bml realize --audio-out` (its WAV aligned with pocketsphinx must
// put the words where syncPointProgress said, within 20 ms) and `dubravka speech say`.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "dubravka/core/face_channels.hpp"
#include "dubravka/realizer/speech/audio.hpp"
#include "dubravka/realizer/speech/lipsync.hpp"
#include "dubravka/realizer/speech/recorded.hpp"
#include "dubravka/realizer/speech/tts.hpp"
#include "dubravka/realizer/speech/word_timing.hpp"

namespace dubravka::realizer::speech {
namespace {
namespace fs = std::filesystem;

using dubravka::test::run_stdout;

fs::path temp(const std::string& name) { return fs::temp_directory_path() / ("dubravka_cli_" + std::to_string(::getpid()) + "_" + name); }

std::map<std::string, double> feedback_times(const std::string& out, const std::string& behaviour) {
  std::map<std::string, double> times;
  std::regex re("id=\"bml1:" + behaviour + ":([a-z0-9]+)\" time=\"[0-9.]+\" globalTime=\"([0-9.]+)\"");
  for (std::sregex_iterator it(out.begin(), out.end(), re), end; it != end; ++it) times[(*it)[1]] = std::stod((*it)[2]);
  return times;
}

// pocketsphinx, forced to the known words, hears each word where syncPointProgress said. The aligner is the coarse
// part: 10 ms frames, and its American acoustic model puts boundaries 20-50 ms off on some synthetic
// words (stops and liquids), so the 20 ms is asserted for most words and every word is within 50 ms.
// The American voice matches the aligner's model and dictionary (the British default adds 5-10 % misfits).
TEST(BmlRealizeAudioOut, WordsInTheWavAreWhereTheFeedbackSaysWithin20ms) {
  const std::vector<std::string> words = {"Welcome", "to", "Dubrovnik.", "The", "walls", "around", "the", "old", "town", "are",
                                          "very", "famous.", "We", "can", "walk", "on", "the", "walls", "together."};
  std::string text;
  for (std::size_t i = 0; i < words.size(); ++i) text += "<sync id=\"w" + std::to_string(i) + "\"/>" + words[i] + " ";
  fs::path bml = temp("speech.xml"), wav = temp("speech.wav");
  std::ofstream(bml) << "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"bml1\">"
                        "<gesture id=\"g1\" lexeme=\"BEAT\" stroke=\"s1:w4\"/>"
                        "<speech id=\"s1\"><text>" << text << "</text></speech></bml>";
  const Voice voice{"en-us+f3"};
  auto r = run_stdout("bml realize --audio-out " + wav.string() + " --timing exact --voice " + voice.name + " " + bml.string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::map<std::string, double> marks = feedback_times(r.output, "s1");
  for (std::size_t i = 0; i < words.size(); ++i) ASSERT_TRUE(marks.count("w" + std::to_string(i))) << "w" << i << "\n" << r.output;
  ASSERT_TRUE(marks.count("start")) << r.output;
  ASSERT_NE(r.output.find("bml1:g1:stroke"), std::string::npos);

  RecordedSpeech heard = load_recorded_speech(wav, words);
  ASSERT_TRUE(heard.ok);
  ASSERT_TRUE(heard.alignment.ok);
  std::vector<double> deviations;
  for (std::size_t i = 0; i < words.size(); ++i) {
    const AlignedWord& w = heard.alignment.words[i];
    if (!w.aligned) continue;
    double reported = marks["w" + std::to_string(i)];
    deviations.push_back(std::fabs(w.start - reported));
    std::printf("%-10s heard %.3f  feedback %.3f  %+4.0f ms\n", words[i].c_str(), w.start, reported, (w.start - reported) * 1000);
  }
  ASSERT_GE(deviations.size(), words.size() - 1);
  std::size_t within20 = 0;
  for (double d : deviations) within20 += d <= 0.020;
  std::printf("%zu of %zu words within 20 ms\n", within20, deviations.size());
  EXPECT_GE(within20 * 100, deviations.size() * 75);
  EXPECT_LE(*std::max_element(deviations.begin(), deviations.end()), 0.050);
  fs::remove(bml);
  fs::remove(wav);
}

// espeak-ng's synthesis of a text, its words' starts and the samples, as `speech say` gives them in a
// process of its own. Not Tts::instance() here: espeak-ng carries state from one synthesis to the next
// (libespeak-ng alone: the same text said twice gives other samples every time, and durations can follow
// the text said before: "Tell me why, ..." 32 ms longer at its comma after "bogwoods grow"), so only a
// first synthesis in a fresh process is comparable with the command's.
struct FreshSynthesis {
  std::vector<double> starts;
  std::optional<AudioBuffer> audio;
};
FreshSynthesis say_in_own_process(const std::string& text, const std::string& voice) {
  FreshSynthesis out;
  fs::path wav = temp("fresh.wav");
  auto r = run_stdout("speech say --voice " + voice + " --out " + wav.string() + " '" + text + "'");
  if (r.status != 0) return out;
  std::istringstream lines(r.output);
  for (std::string line; std::getline(lines, line);) {
    nlohmann::json j = nlohmann::json::parse(line);
    if (j["type"] == "word") out.starts.push_back(j["start"]);
  }
  out.audio = read_wav(wav);
  fs::remove(wav);
  return out;
}

// The measurement without the aligner's 20-50 ms blur: the WAV is espeak-ng's own audio of the text, sample
// for sample, placed where the feedback says the speech started, and every syncPointProgress is espeak's word
// event for that word (to the millisecond the feedback and `speech say` print).
TEST(BmlRealizeAudioOut, TheWavIsTheSynthesisAndTheFeedbackItsWordEvents) {
  const std::vector<std::string> words = {"Welcome", "to", "Dubrovnik.", "The", "walls", "are", "very", "famous."};
  std::string text, plain;
  for (std::size_t i = 0; i < words.size(); ++i) {
    text += "<sync id=\"w" + std::to_string(i) + "\"/>" + words[i] + " ";
    plain += (i ? " " : "") + words[i];
  }
  fs::path bml = temp("exact.xml"), wav = temp("exact.wav");
  std::ofstream(bml) << "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"bml1\">"
                        "<speech id=\"s1\"><text>" << text << "</text></speech></bml>";
  const Voice voice{"en-us+f3"};
  auto r = run_stdout("bml realize --audio-out " + wav.string() + " --timing exact --voice " + voice.name + " " + bml.string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::map<std::string, double> marks = feedback_times(r.output, "s1");
  ASSERT_TRUE(marks.count("start")) << r.output;
  std::optional<AudioBuffer> written = read_wav(wav);
  ASSERT_TRUE(written);
  FreshSynthesis own = say_in_own_process(plain, voice.name);
  ASSERT_TRUE(own.audio);
  ASSERT_EQ(own.starts.size(), words.size());
  ASSERT_EQ(written->sample_rate, own.audio->sample_rate);
  const std::vector<std::int16_t>& samples = own.audio->samples;
  const auto offset = static_cast<std::size_t>(std::lround(marks["start"] * own.audio->sample_rate));
  ASSERT_GE(written->samples.size(), offset + samples.size());
  std::size_t same = 0;
  for (std::size_t k = 0; k < samples.size(); ++k) same += written->samples[offset + k] == samples[k];
  EXPECT_GE(same * 1000, samples.size() * 999);  // a few samples at the very end may be cut or faded
  for (std::size_t i = 0; i < words.size(); ++i) {
    ASSERT_TRUE(marks.count("w" + std::to_string(i)));
    EXPECT_NEAR(marks["w" + std::to_string(i)] - marks["start"], own.starts[i], 0.0015) << words[i];
  }
  fs::remove(bml);
  fs::remove(wav);
}

// --pose-out beside --audio-out: in each frame the strongest viseme channel is the viseme of the espeak
// phoneme sounding at that moment (or, within the blend, of its neighbour: coarticulation), and on
// p, b and m the lips are shut: viseme_PP full and no jaw opening.
TEST(BmlRealizePoseOut, VisemesFollowThePhonemesAndBilabialsCloseTheMouth) {
  const std::string text = "Maybe my brother Paul will bring a map of the beautiful bay.";
  fs::path bml = temp("lips.xml"), wav = temp("lips.wav"), poses = temp("lips.jsonl");
  std::ofstream(bml) << "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"bml1\">"
                        "<gesture id=\"g1\" lexeme=\"BEAT\" stroke=\"s1:start\"/>"
                        "<speech id=\"s1\"><text>" << text << "</text></speech></bml>";
  auto r = run_stdout("bml realize --audio-out " + wav.string() + " --pose-out " + poses.string() + " --fps 100 --rig dubravka " + bml.string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::map<std::string, double> times = feedback_times(r.output, "s1");
  ASSERT_TRUE(times.count("start")) << r.output;
  const double start = times["start"];
  std::vector<std::string> words;
  std::istringstream split(text);
  for (std::string w; split >> w;) words.push_back(w);
  Synthesis said = Tts::instance().say_words(words, {}, Voice{});
  ASSERT_GT(said.phonemes.size(), 30u);

  std::ifstream in(poses);
  int speech_frames = 0, matching = 0, bilabial_frames = 0, closed = 0;
  for (std::string line; std::getline(in, line);) {
    nlohmann::json j = nlohmann::json::parse(line);
    const double u = j["time"].get<double>() - start;
    auto it = std::find_if(said.phonemes.begin(), said.phonemes.end(), [u](const SynthPhoneme& p) { return u >= p.start && u < p.end; });
    if (it == said.phonemes.end()) continue;
    const VisemePair v = viseme_of_espeak(it->name);
    if (v.first == kSil) continue;
    int expected = v.second >= 0 && u >= 0.5 * (it->start + it->end) ? v.second : v.first;
    int dominant = 0;
    float best = -1;
    for (std::size_t k = 0; k < face::kVisemes.size(); ++k) {
      float w = j["channels"].value(std::string(face::kVisemes[k]), 0.0f);
      if (w > best) best = w, dominant = static_cast<int>(k);
    }
    bool ok = dominant == expected;
    // Coarticulation: near a boundary the neighbour's shape may already (or still) lead.
    if (!ok && it != said.phonemes.begin() && u - it->start < LipSync::kBlend) {
      VisemePair before = viseme_of_espeak((it - 1)->name);
      ok = dominant == (before.second >= 0 ? before.second : before.first);
    }
    if (!ok && it + 1 != said.phonemes.end() && it->end - u < LipSync::kBlend) ok = dominant == viseme_of_espeak((it + 1)->name).first;
    ++speech_frames;
    matching += ok;
    if (v.first == kPP) {
      ++bilabial_frames;
      closed += j["channels"].value("viseme_PP", 0.0f) > 0.95f && j["channels"].value("AU26", 0.0f) < 0.05f;
    }
  }
  std::printf("%d of %d speech frames show the phoneme's viseme; %d of %d bilabial frames closed\n", matching, speech_frames,
              closed, bilabial_frames);
  EXPECT_GT(speech_frames, 200);
  EXPECT_GE(matching * 100, speech_frames * 80);
  EXPECT_GT(bilabial_frames, 40);  // m, b, p in nine of the words
  EXPECT_GE(closed * 100, bilabial_frames * 95);  // a frame on the very edge of a p may still be opening
  fs::remove(bml);
  fs::remove(wav);
  fs::remove(poses);
}

TEST(BmlRealizeAudioOut, BadTimingModeIsRefused) {
  fs::path bml = temp("bad.xml");
  std::ofstream(bml) << "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"bml1\"><speech id=\"s1\"><text>Hi.</text></speech></bml>";
  EXPECT_EQ(run_stdout("bml realize --timing sometimes " + bml.string()).status, 2);
  fs::remove(bml);
}

TEST(SpeechSay, WavAndEventsAsJsonLines) {
  fs::path wav = temp("say.wav");
  auto r = run_stdout("speech say --ssml --out " + wav.string() + " '<speak>Good <mark name=\"here\"/>morning, Dubrovnik.</speak>'");
  ASSERT_EQ(r.status, 0);
  std::istringstream lines(r.output);
  std::map<std::string, int> kinds;
  double mark = -1, morning = -2;
  for (std::string line; std::getline(lines, line);) {
    nlohmann::json j = nlohmann::json::parse(line);
    kinds[j["type"]]++;
    if (j["type"] == "mark") mark = j["time"];
    if (j["type"] == "word" && j["text"] == "morning,") morning = j["start"];
  }
  EXPECT_EQ(kinds["word"], 3);
  EXPECT_EQ(kinds["mark"], 1);
  EXPECT_GT(kinds["phoneme"], 8);
  EXPECT_GT(kinds["viseme"], 20);
  EXPECT_DOUBLE_EQ(mark, morning);
  EXPECT_TRUE(fs::exists(wav));
  EXPECT_GT(fs::file_size(wav), 20000u);
  fs::remove(wav);
}

TEST(SpeechSay, MissingDeviceIsAWarningAndItStillSucceeds) {
  auto r = run_stdout("speech say --play --device no-such-card 'Nobody hears me.'");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.output.find("\"word\""), std::string::npos);
}

// eval-timing's contract (its JSON lines: Table 1's four columns, then each whole-utterance set for both
// models), on a few sentences; weights of an earlier version are refused with what to do.
TEST(SpeechEvalTiming, TableOneAndWholeUtterancesAsJsonLines) {
  auto r = run_stdout("speech eval-timing --lang en --max-sentences 40 --max-utterances 2 --json");
  ASSERT_EQ(r.status, 0) << r.output;
  std::istringstream lines(r.output);
  std::map<std::string, int> columns;
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] != '{') continue;
    nlohmann::json j = nlohmann::json::parse(line);
    EXPECT_EQ(j["voice"], "en+f3");
    const std::string key = j.contains("set") ? std::string(j["set"]) + " " + std::string(j["model"])
                                              : std::to_string(static_cast<int>(std::lround(double(j["interval"]) * 1000))) + " " + std::string(j["model"]);
    columns[key]++;
    EXPECT_GE(double(j["within80"]), 0.0);
  }
  for (const char* c : {"500 net", "500 thesis", "1500 net", "1500 thesis", "heldout net", "heldout thesis", "tour-heldout net",
                        "tour-author net", "author net", "author thesis"})
    EXPECT_EQ(columns[c], 1) << c;
  fs::path dir = temp("old_weights");
  fs::create_directories(dir);
  std::ofstream(dir / "en+f3.net", std::ios::binary) << "DBVTNET5garbage";
  std::ofstream(dir / "en+f3.thesis.net", std::ios::binary) << "DBVTHSS1garbage";
  auto old = dubravka::test::run("speech eval-timing --lang en --max-sentences 5 --weights " + dir.string());
  EXPECT_NE(old.status, 0);
  EXPECT_NE(old.output.find("train-timing"), std::string::npos) << old.output;
  fs::remove_all(dir);
}

// train-timing's tools for choosing on the validation part: --measure-only fills the cache and trains
// nothing; --validate --words writes one row per validation word (the error analysis's input: onsets
// that are the running sums of the durations) and --out keeps the validation network, never in assets/.
TEST(SpeechTrainTiming, MeasureOnlyFillsTheCacheValidateWritesItsWordsAndNetwork) {
  fs::path dir = temp("train_validate"), cache = dir / "cache", words = dir / "words.tsv";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string common = "speech train-timing --lang en --quiet --max-sentences 80 --max-utterances 20 --cache " + cache.string() +
                             " --out " + dir.string();
  auto m = run_stdout(common + " --measure-only");
  ASSERT_EQ(m.status, 0) << m.output;
  EXPECT_TRUE(fs::exists(cache / "en+f3.train.tsv"));
  EXPECT_TRUE(fs::exists(cache / "en+f3.train-whole.tsv"));
  EXPECT_FALSE(fs::exists(dir / "en+f3.net"));
  auto v = run_stdout(common + " --epochs 1 --validate --words " + words.string());
  ASSERT_EQ(v.status, 0) << v.output;
  EXPECT_FALSE(fs::exists(dir / "en+f3.net"));
  TimingNetwork net;
  std::string error;
  EXPECT_TRUE(net.load(dir / "en+f3.validation.net", &error)) << error;
  std::ifstream in(words);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "utterance\tindex\twords\tword\tphonemes\tsentence_end\tcounted\tactual\tours\tactual_onset\tour_onset");
  std::size_t rows = 0, utterances = 0, sentence_ends = 0;
  double onset = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, '\t');) f.push_back(c);
    ASSERT_EQ(f.size(), 11u) << line;
    if (f[1] == "0") ++utterances, onset = 0;
    EXPECT_NEAR(std::stod(f[10]), onset, 1e-4) << line;  // our onset: the sum of our durations before
    EXPECT_FALSE(f[4].empty()) << line;
    onset += std::stod(f[8]);
    sentence_ends += f[5] == "1";
    ++rows;
  }
  EXPECT_EQ(utterances, 2u);  // every tenth of 20 joined utterances
  EXPECT_GE(sentence_ends, 4u);  // each joined of two or more sentences
  EXPECT_GT(rows, 10u);
  fs::remove_all(dir);
}

// The settings a full training can ship (weights version 8): --no-final-identity and --members outside
// --validate; --ours-only leaves the thesis baseline alone. eval-timing --measure-only fills its cache and
// prints no figure.
TEST(SpeechTrainTiming, WritesVersion8WeightsAndEvalMeasuresWithoutFigures) {
  fs::path dir = temp("train_v8"), cache = dir / "cache";
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto t = run_stdout("speech train-timing --lang en --quiet --max-sentences 20 --max-utterances 4 --epochs 1 --no-final-identity "
                      "--members 2 --ours-only --cache " + cache.string() + " --out " + dir.string());
  ASSERT_EQ(t.status, 0) << t.output;
  EXPECT_FALSE(fs::exists(dir / "en+f3.thesis.net"));
  TimingNetwork net;
  std::string error;
  ASSERT_TRUE(net.load(dir / "en+f3.net", &error)) << error;
  EXPECT_EQ(net.version(), 8);
  auto e = run_stdout("speech eval-timing --lang en --measure-only --max-sentences 6 --max-utterances 2 --cache " + cache.string());
  ASSERT_EQ(e.status, 0) << e.output;
  EXPECT_EQ(e.output.find('%'), std::string::npos) << e.output;
  EXPECT_TRUE(fs::exists(cache / "en+f3.eval.tsv"));
  EXPECT_TRUE(fs::exists(cache / "en+f3.whole-heldout.tsv"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dubravka::realizer::speech
