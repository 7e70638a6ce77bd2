#include <gtest/gtest.h>

#include <sys/mount.h>

#include <fstream>
#include <sstream>

#include "dubravka/core/behaviour_messages.hpp"
#include "dubravka/core/event_log.hpp"
#include "dubravka/core/local_bus.hpp"
#include "dubravka/core/media.hpp"
#include "test_support.hpp"

using namespace dubravka;
using dubravka::testing::TempDir;

namespace {

const MessageRegistry& registry() {
  static const MessageRegistry r = MessageRegistry::with_core_types();
  return r;
}

std::vector<Message> read_all(const std::string& text, std::vector<Diagnostic>* problems = nullptr) {
  std::istringstream in(text);
  EventLogReader reader(in, "test.jsonl", registry());
  std::vector<Message> out;
  while (auto m = reader.next()) out.push_back(std::move(*m));
  if (problems) *problems = reader.problems();
  return out;
}

const std::string kHeader = "{\"dubravka_event_log\":1}\n";

}  // namespace

TEST(EventLog, RoundTripKeepsEveryFieldAndTypedPayloads) {
  TempDir dir;
  VirtualClock clock(from_ns(1'000'000'123));
  {
    EventLogWriter writer(dir / "log.jsonl");
    Message a = make_message(SourceStatus{"camera.front", SourceStatus::State::Failed, "unplugged"}, "camera.front",
                             from_ns(999), clock);
    a.sequence = 7;
    Message b = make_message(BmlRequest{"dubravka", "<bml id=\"b1\"/>", BmlPriority::Interrupt}, "dialogue", from_ns(5), clock);
    b.sequence = 8;
    writer.write(a);
    writer.write(b);
    EXPECT_EQ(writer.written(), 2u);
  }
  std::vector<Diagnostic> problems;
  auto messages = read_event_log(dir / "log.jsonl", registry(), &problems);
  EXPECT_TRUE(problems.empty());
  ASSERT_EQ(messages.size(), 2u);
  EXPECT_EQ(messages[0].type, "input.source.status");
  EXPECT_EQ(messages[0].source, "camera.front");
  EXPECT_EQ(messages[0].sequence, 7u);
  EXPECT_EQ(to_ns(messages[0].origin), 999);
  EXPECT_EQ(to_ns(messages[0].created), 1'000'000'123);
  ASSERT_NE(messages[0].get<SourceStatus>(), nullptr);
  EXPECT_EQ(messages[0].get<SourceStatus>()->state, SourceStatus::State::Failed);
  EXPECT_EQ(messages[0].get<SourceStatus>()->detail, "unplugged");
  ASSERT_NE(messages[1].get<BmlRequest>(), nullptr);
  EXPECT_EQ(messages[1].get<BmlRequest>()->xml, "<bml id=\"b1\"/>");
  EXPECT_EQ(messages[1].get<BmlRequest>()->priority, BmlPriority::Interrupt);
  // Written again, the log is the same text.
  EXPECT_EQ(encode_event_line(messages[1]), encode_event_line([&] {
              Message b = make_message(BmlRequest{"dubravka", "<bml id=\"b1\"/>", BmlPriority::Interrupt}, "dialogue",
                                       from_ns(5), clock);
              b.sequence = 8;
              return b;
            }()));
}

TEST(EventLog, UnknownTypesSurviveAsJson) {
  auto messages = read_all(kHeader +
                           "{\"seq\":1,\"type\":\"future.thing\",\"source\":\"x\",\"origin_ns\":1,\"created_ns\":2,"
                           "\"payload\":{\"k\":[1,2]}}\n");
  ASSERT_EQ(messages.size(), 1u);
  EXPECT_EQ(messages[0].payload_json()["k"][1], 2);
}

TEST(EventLog, BadLinesAreReportedWithTheirLineAndSkipped) {
  std::vector<Diagnostic> problems;
  auto messages = read_all(kHeader +
                               "{\"seq\":1,\"type\":\"a\",\"origin_ns\":1,\"created_ns\":1}\n"
                               "{\"seq\":2,\"type\":\"a\",\"origin_ns\":1,\n"               // line 3: broken JSON
                               "[1,2]\n"                                                     // line 4: not an object
                               "{\"seq\":-3,\"type\":\"a\",\"origin_ns\":1,\"created_ns\":1}\n"  // line 5: bad seq
                               "{\"seq\":4,\"type\":7,\"origin_ns\":1,\"created_ns\":1}\n"       // line 6: bad type
                               "{\"seq\":5,\"type\":\"input.source.status\",\"origin_ns\":1,\"created_ns\":1,"
                               "\"payload\":{\"device\":\"d\",\"state\":\"exploded\"}}\n"       // line 7: bad payload
                               "{\"seq\":6,\"type\":\"a\",\"origin_ns\":1,\"created_ns\":1}\n",
                           &problems);
  ASSERT_EQ(problems.size(), 5u);
  EXPECT_EQ(problems[0].line, 3);
  EXPECT_NE(problems[0].reason.find("malformed JSON"), std::string::npos);
  EXPECT_EQ(problems[1].line, 4);
  EXPECT_EQ(problems[2].line, 5);
  EXPECT_NE(problems[2].reason.find("seq"), std::string::npos);
  EXPECT_EQ(problems[3].line, 6);
  EXPECT_EQ(problems[4].line, 7);
  EXPECT_NE(problems[4].reason.find("exploded"), std::string::npos);
  // The well-formed lines, and the message whose payload did not fit (kept as JSON), are all there.
  ASSERT_EQ(messages.size(), 3u);
  EXPECT_EQ(messages[1].sequence, 5u);
  EXPECT_EQ(messages[1].get<SourceStatus>(), nullptr);
  EXPECT_EQ(messages[1].payload_json()["state"], "exploded");
  EXPECT_EQ(problems[0].to_string().rfind("test.jsonl:3", 0), 0u);
}

TEST(EventLog, TruncatedLastLineIsNamedAsSuch) {
  std::vector<Diagnostic> problems;
  auto messages = read_all(kHeader + "{\"seq\":1,\"type\":\"a\",\"origin_ns\":1,\"created_ns\":1}\n{\"seq\":2,\"ty",
                           &problems);
  EXPECT_EQ(messages.size(), 1u);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].line, 3);
  EXPECT_NE(problems[0].reason.find("truncated"), std::string::npos);
}

TEST(EventLog, StrictModeStopsAtTheFirstBadLine) {
  std::istringstream in(kHeader + "{\"seq\":1}\n");
  EventLogReader reader(in, "strict.jsonl", registry(), EventLogReadOptions{true});
  try {
    reader.next();
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.diagnostics().at(0).line, 2);
    EXPECT_NE(std::string(e.what()).find("strict.jsonl:2"), std::string::npos);
  }
}

TEST(EventLog, RefusesFilesThatAreNotEventLogs) {
  TempDir dir;
  EXPECT_THROW(EventLogReader(dir / "missing.jsonl", registry()), InputError);
  for (const std::string& text : {std::string(""), std::string("hello\n"), std::string("{\"dubravka_event_log\":99}\n")}) {
    std::istringstream in(text);
    EXPECT_THROW(EventLogReader(in, "x", registry()), InputError) << text;
  }
  std::string message;
  try {
    std::istringstream in("{\"dubravka_event_log\":2}\n");
    EventLogReader reader(in, "v2.jsonl", registry());
  } catch (const InputError& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("v2.jsonl:1:1: event log version 2 is not supported"), std::string::npos) << message;
}

TEST(EventLog, WriterAttachedToTheBusLogsEverything) {
  TempDir dir;
  VirtualClock clock;
  {
    LocalBus bus;
    EventLogWriter writer(dir / "bus.jsonl");
    writer.attach(bus, "input.*");
    for (int i = 0; i < 1000; ++i)
      bus.publish(make_message(SourceStatus{"d" + std::to_string(i), SourceStatus::State::Started, ""}, "src", from_ns(i), clock));
    bus.publish(make_message(Utterance{"hello", "left", "s", "b"}, "dialogue", from_ns(0), clock));  // not input.*
    bus.shutdown();
    writer.close();
    EXPECT_EQ(writer.written(), 1000u);
  }
  auto messages = read_event_log(dir / "bus.jsonl", registry());
  ASSERT_EQ(messages.size(), 1000u);
  for (std::size_t i = 0; i < messages.size(); ++i) EXPECT_EQ(messages[i].sequence, i + 1);
}

TEST(EventLog, UnwritablePathIsAClearError) {
  try {
    EventLogWriter writer("/nonexistent-folder/x.jsonl");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-folder/x.jsonl"), std::string::npos);
  }
}

TEST(EventLog, NumbersTooLargeForAnyTypeAreABadLineNotACrash) {
  // Found by fuzzing: nlohmann throws out_of_range, not parse_error, for 1E7156.
  std::vector<Diagnostic> problems;
  auto messages = read_all(kHeader + "{\"seq\":1,\"type\":\"a\",\"origin_ns\":1E7156,\"created_ns\":1}\n", &problems);
  EXPECT_TRUE(messages.empty());
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].line, 2);
}

// A kiosk's log folder fills up: with keep_going() the writer neither throws nor stops the kiosk; the
// messages it could not write are counted, and once space is back it writes again, appending to the same
// file, which still reads (the line cut by the failure is skipped as a bad line).
TEST(EventLog, AFullDiskLosesMessagesWithoutThrowingAndWritingResumesWhenSpaceIsBack) {
  TempDir dir;
  const auto mnt = dir / "small";
  std::filesystem::create_directories(mnt);
  if (::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=256k") != 0) GTEST_SKIP() << "cannot mount a small tmpfs here (not root?)";
  struct Unmount {
    std::filesystem::path p;
    ~Unmount() { ::umount2(p.c_str(), MNT_DETACH); }
  } unmount{mnt};
  VirtualClock clock;
  EventLogWriter writer(mnt / "events.jsonl");
  writer.keep_going(std::chrono::seconds(1));
  auto publish = [&](int i) {
    clock.advance(std::chrono::milliseconds(10));
    writer.write(make_message(SourceStatus{"mic" + std::to_string(i), SourceStatus::State::Started, std::string(200, 'x')},
                              "src", clock.now(), clock));
  };
  int i = 0;
  for (; i < 100; ++i) publish(i);
  EXPECT_FALSE(writer.status().failing);
  {  // the rest of the disk taken by something else
    std::ofstream filler(mnt / "filler", std::ios::binary);
    const std::string block(4096, 'f');
    while (filler.write(block.data(), static_cast<std::streamsize>(block.size())) && filler.flush()) {}
  }
  for (; i < 400 && !writer.status().failing; ++i) publish(i);
  ASSERT_TRUE(writer.status().failing) << "the full disk was never noticed";
  EXPECT_NE(writer.status().reason.find("No space left"), std::string::npos) << writer.status().reason;
  for (int k = 0; k < 50; ++k) publish(i++);  // within the retry interval: lost, no throw
  EXPECT_TRUE(writer.status().failing);
  const std::uint64_t lost = writer.status().lost;
  EXPECT_GE(lost, 50u);
  std::filesystem::remove(mnt / "filler");
  clock.advance(std::chrono::seconds(2));
  for (int k = 0; k < 20; ++k) publish(i++);
  EXPECT_FALSE(writer.status().failing) << writer.status().reason;
  EXPECT_EQ(writer.status().lost, lost);
  writer.close();
  EventLogReader reader(mnt / "events.jsonl", registry());
  std::vector<Message> back;
  while (auto m = reader.next()) back.push_back(std::move(*m));
  ASSERT_GE(back.size(), 120u);
  ASSERT_NE(back.back().get<SourceStatus>(), nullptr);
  EXPECT_EQ(back.back().get<SourceStatus>()->device, "mic" + std::to_string(i - 1)) << "the last message, after the disk had room again";
}
