#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "dubravka/core/clock.hpp"
#include "dubravka/realizer/speech/audio.hpp"
#include "dubravka/realizer/speech/recorded.hpp"

namespace dubravka::realizer::speech {
namespace {
namespace fs = std::filesystem;

fs::path temp(const std::string& name) { return fs::temp_directory_path() / ("dubravka_speech_" + std::to_string(::getpid()) + "_" + name); }

TEST(Wav, RoundTrip) {
  AudioBuffer a;
  a.sample_rate = 22050;
  for (int i = 0; i < 22050; ++i) a.samples.push_back(static_cast<std::int16_t>(8000 * std::sin(i * 0.05)));
  fs::path f = temp("roundtrip.wav");
  std::string error;
  ASSERT_TRUE(write_wav(f, a, &error)) << error;
  auto b = read_wav(f, &error);
  ASSERT_TRUE(b) << error;
  EXPECT_EQ(b->sample_rate, 22050);
  ASSERT_EQ(b->samples.size(), a.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); i += 997) EXPECT_NEAR(b->samples[i], a.samples[i], 1);
  fs::remove(f);
}

TEST(Wav, UnreadableFileIsAClearError) {
  fs::path f = temp("garbage.wav");
  std::ofstream(f) << "this is not audio at all";
  std::string error;
  EXPECT_FALSE(read_wav(f, &error));
  EXPECT_NE(error.find(f.string()), std::string::npos) << error;
  EXPECT_FALSE(read_wav(temp("missing.wav"), &error));
  RecordedSpeech r = load_recorded_speech(f, {"hello"});
  EXPECT_FALSE(r.ok);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings[0].find("silent"), std::string::npos);
  fs::remove(f);
}

TEST(Resample, KeepsDurationAndPitch) {
  AudioBuffer a;
  a.sample_rate = 22050;
  for (int i = 0; i < 22050; ++i) a.samples.push_back(static_cast<std::int16_t>(10000 * std::sin(2 * M_PI * 440 * i / 22050.0)));
  AudioBuffer b = resample(a, 16000);
  EXPECT_EQ(b.sample_rate, 16000);
  EXPECT_NEAR(static_cast<double>(b.samples.size()), 16000, 2);
  int crossings = 0;
  for (std::size_t i = 1; i < b.samples.size(); ++i) crossings += (b.samples[i - 1] < 0) != (b.samples[i] < 0);
  EXPECT_NEAR(crossings, 880, 4);
}

TEST(AudioOutput, MissingDeviceIsAWarningAndTheAgentGoesOnSilently) {
  AudioOutput::Options o;
  o.device = "no-such-sound-card-xyz";
  AudioOutput out(o);
  std::string warning;
  EXPECT_FALSE(out.open(&warning));
  EXPECT_FALSE(out.ok());
  EXPECT_NE(warning.find("goes on silently"), std::string::npos) << warning;
  std::vector<std::int16_t> samples(1000, 100);
  out.play(samples.data(), samples.size());  // dropped, no crash
  EXPECT_FALSE(out.playing());
  EXPECT_EQ(out.position(), 0.0);
  AudioOutput::Options bad_index;
  bad_index.device = "999";
  AudioOutput out2(bad_index);
  EXPECT_FALSE(out2.open(&warning));
  EXPECT_NE(warning.find("999"), std::string::npos) << warning;
}

TEST(AudioLockedClock, FollowsTheSoundAndNeverGoesBack) {
  VirtualClock base(TimePoint{} + std::chrono::seconds(10));
  AudioLockedClock clock(base);
  EXPECT_EQ(clock.now(), base.now());
  std::optional<TimePoint> heard = TimePoint{} + std::chrono::milliseconds(10030);  // the sound runs 30 ms late... ahead
  clock.set_position_source([&] { return heard; });
  EXPECT_EQ(clock.now(), TimePoint{} + std::chrono::milliseconds(10030));
  heard = TimePoint{} + std::chrono::milliseconds(10010);  // the device reports an earlier position
  EXPECT_EQ(clock.now(), TimePoint{} + std::chrono::milliseconds(10030));  // never backwards
  base.advance(std::chrono::milliseconds(100));
  heard.reset();  // the sound ended: run with the base clock and the drift learned (10 ms)
  EXPECT_EQ(clock.now(), TimePoint{} + std::chrono::milliseconds(10110));
  EXPECT_EQ(clock.drift(), std::chrono::milliseconds(10));
}

TEST(Recorded, AlignsARealRecordingWithItsText) {
  fs::path wav = fs::path(DUBRAVKA_SHARED_SPEECH) / "librispeech" / "another_door.wav";
  if (!fs::exists(wav)) GTEST_SKIP() << "no shared speech at " << wav;
  std::vector<std::string> words = {"And", "he", "walked", "immediately", "out", "of", "the", "apartment", "by", "another", "door."};
  RecordedSpeech r = load_recorded_speech(wav, words);
  ASSERT_TRUE(r.ok);
  ASSERT_TRUE(r.alignment.ok) << (r.warnings.empty() ? "" : r.warnings[0]);
  int aligned = 0;
  for (std::size_t i = 0; i < words.size(); ++i) {
    aligned += r.alignment.words[i].aligned;
    if (i) { EXPECT_GE(r.alignment.words[i].start, r.alignment.words[i - 1].start); }
    EXPECT_LE(r.alignment.words[i].end, r.audio.duration() + 0.02);
  }
  EXPECT_GE(aligned, 10);
  EXPECT_GT(r.alignment.words.back().start, r.audio.duration() * 0.6);
  EXPECT_GT(r.alignment.phones.size(), 25u);
  // Lips move during the words and rest before the first one.
  MouthFrame f = r.lips.at(0.5 * (r.alignment.words[3].start + r.alignment.words[3].end));
  EXPECT_LT(f.visemes[kSil], 0.9f);
}

}  // namespace
}  // namespace dubravka::realizer::speech
