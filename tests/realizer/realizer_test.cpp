// Scheduler, control API and feedback, driven on a virtual clock.
#include <map>
#include <set>

#include "dubravka/core/local_bus.hpp"
#include "realizer_test_support.hpp"

namespace dubravka::realizer::test {
namespace {

constexpr double kMs = 0.001;

std::string bml(const std::string& id, const std::string& body, const std::string& extra = "") {
  return R"(<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" id=")" + id + "\" " + extra + ">" + body + "</bml>";
}
const std::string kNod = R"(<head id="nod" lexeme="NOD"/>)";
const std::string kLongNod = R"(<head id="nod" lexeme="NOD" start="0" end="10"/>)";

std::vector<std::string> ids_of(const std::vector<Feedback>& fs, std::string_view kind) {
  std::vector<std::string> out;
  for (const Feedback& f : fs)
    if (f.kind == kind) out.push_back(f.id);
  return out;
}

TEST(Realizer, SingleBlockFeedbackInOrder) {
  Harness h;
  EXPECT_EQ(h.realizer().submit(bml("b1", kNod)), std::vector<std::string>{"b1"});
  h.run_to_end();
  ASSERT_FALSE(h.feedback.empty());
  EXPECT_EQ(h.feedback.front().kind, "predictionFeedback");
  std::vector<std::string> expected = {"b1:start", "b1:nod:start", "b1:nod:ready", "b1:nod:strokeStart", "b1:nod:stroke",
                                       "b1:nod:strokeEnd", "b1:nod:relax", "b1:nod:end", "b1:end"};
  std::vector<std::string> progress;
  for (const Feedback& f : h.feedback)
    if (f.kind == "blockProgress" || f.kind == "syncPointProgress") progress.push_back(f.id);
  EXPECT_EQ(progress, expected);
  EXPECT_NEAR(h.time_of("blockProgress", "b1:end"), 0.6, kMs);
  EXPECT_EQ(h.feedback[1].xml,
            R"(<blockProgress xmlns="http://www.bml-initiative.org/bml/bml-1.0" id="b1:start" globalTime="0.000" characterId="dubravka"/>)");
  EXPECT_NE(h.feedback.back().xml.find(R"(globalTime="0.600")"), std::string::npos);
  EXPECT_TRUE(h.realizer().idle());
  EXPECT_EQ(h.realizer().state("b1"), BlockState::Done);
}

TEST(Realizer, SpeechSyncPointsAreReported) {
  Harness h;
  h.realizer().submit(bml("b1", R"(<speech id="s"><text>Welcome to <sync id="city"/> Dubrovnik.</text></speech>)"));
  h.run_to_end();
  EXPECT_EQ(ids_of(h.feedback, "syncPointProgress"), (std::vector<std::string>{"b1:s:start", "b1:s:city", "b1:s:end"}));
  const Feedback prediction = h.of_kind("predictionFeedback").at(0);
  EXPECT_NE(prediction.xml.find(R"(<sync id="city" ref=")"), std::string::npos) << prediction.xml;
  EXPECT_NE(prediction.xml.find(R"(<bml id="b1" globalStart="0.000")"), std::string::npos) << prediction.xml;
}

TEST(Realizer, MergeStartsNow) {
  Harness h;
  h.realizer().submit(bml("b1", kLongNod));
  h.run_until(1);
  h.realizer().submit(bml("b2", R"(<gesture id="g" lexeme="BEAT"/>)"));
  h.run_to_end();
  EXPECT_NEAR(h.time_of("blockProgress", "b2:start"), 1, kMs);
  EXPECT_NEAR(h.time_of("blockProgress", "b1:end"), 10, kMs);
}

TEST(Realizer, AppendStartsWhenEverythingBeforeHasEnded) {
  Harness h;
  h.realizer().submit(bml("b1", kNod));
  h.realizer().submit(bml("b2", kNod, R"(composition="APPEND")"));
  h.realizer().submit(bml("b3", kNod, R"(composition="APPEND")"));
  h.run_to_end();
  EXPECT_NEAR(h.time_of("blockProgress", "b2:start"), h.time_of("blockProgress", "b1:end"), kMs);
  EXPECT_NEAR(h.time_of("blockProgress", "b3:start"), h.time_of("blockProgress", "b2:end"), kMs);
  EXPECT_NEAR(h.time_of("blockProgress", "b3:end"), 1.8, kMs);
}

TEST(Realizer, MergePriorityOverridesTheBlocksComposition) {
  Harness h;
  h.realizer().submit(bml("b1", kLongNod));
  h.run_until(1);
  h.realizer().submit(bml("b2", R"(<gesture id="g" lexeme="BEAT"/>)", R"(composition="APPEND")"), BmlPriority::Merge);
  h.realizer().submit(bml("b3", R"(<faceLexeme id="f" lexeme="SMILE"/>)", R"(composition="REPLACE")"), BmlPriority::Merge);
  h.run_to_end();
  EXPECT_NEAR(h.time_of("blockProgress", "b2:start"), 1, kMs);
  EXPECT_NEAR(h.time_of("blockProgress", "b3:start"), 1, kMs);
  EXPECT_NEAR(h.time_of("blockProgress", "b1:end"), 10, kMs);  // not replaced
}

TEST(Realizer, ReplaceEndsEarlierBlocks) {
  Harness h;
  h.realizer().submit(bml("b1", kLongNod));
  h.run_until(2);
  h.realizer().submit(bml("b2", kNod, R"(composition="REPLACE")"));
  h.run_to_end();
  EXPECT_NEAR(h.time_of("blockProgress", "b1:end"), 2, kMs);
  EXPECT_EQ(h.count("syncPointProgress", "b1:nod:end"), 0);  // cut short
  EXPECT_NEAR(h.time_of("blockProgress", "b2:start"), 2, kMs);
}

TEST(Realizer, AppendAfterFromTheSharedTests) {
  Harness h;
  for (const char* f : {"testspeech1.xml", "testspeech2.xml", "testspeech3.xml", "testnodappendafter.xml"})
    h.realizer().submit(read_text(shared_bml() / "bmlrealizertester/bml-1/asap/appendafter" / f));
  h.run_to_end();
  double end1 = h.time_of("blockProgress", "bml1:end"), end2 = h.time_of("blockProgress", "bml2:end");
  ASSERT_GT(end1, 0);
  EXPECT_NEAR(h.time_of("blockProgress", "bml2:start"), end1, kMs);
  EXPECT_NEAR(h.time_of("blockProgress", "bml3:start"), end2, kMs);
  EXPECT_NEAR(h.time_of("blockProgress", "bml4:start"), std::max(end1, end2), kMs);
  EXPECT_LT(h.time_of("blockProgress", "bml4:start"), h.time_of("blockProgress", "bml3:end"));  // not after bml3
}

TEST(Realizer, HighPriorityBlockPausesOthersWhichResumeAfterwards) {
  Harness h;
  h.realizer().submit(bml("b1", kLongNod));
  h.run_until(2);
  h.realizer().submit(bml("urgent", kNod), BmlPriority::Interrupt);
  EXPECT_EQ(h.realizer().state("b1"), BlockState::Paused);
  h.run_until(2.3);
  EXPECT_EQ(h.realizer().state("b1"), BlockState::Paused);
  h.run_to_end();
  EXPECT_NEAR(h.time_of("blockProgress", "urgent:end"), 2.6, kMs);
  EXPECT_NEAR(h.time_of("blockProgress", "b1:end"), 10.6, kMs);  // shifted by the 0.6 s pause
  EXPECT_GE(h.of_kind("predictionFeedback").size(), 3u);          // b1, urgent, b1 rescheduled
}

TEST(Realizer, InterruptingTheHighPriorityBlockResumesTheOthers) {
  Harness h;
  h.realizer().submit(bml("b1", kLongNod));
  h.run_until(1);
  h.realizer().submit(bml("urgent", kLongNod), BmlPriority::Interrupt);
  h.run_until(3);
  EXPECT_TRUE(h.realizer().interrupt_block("urgent"));
  EXPECT_EQ(h.realizer().state("b1"), BlockState::Running);
  h.run_to_end();
  EXPECT_NEAR(h.time_of("blockProgress", "urgent:end"), 3, kMs);
  EXPECT_NEAR(h.time_of("blockProgress", "b1:end"), 12, kMs);
}

// Over the bus a high-priority block can only be ended by another block's bmla:interrupt (the kiosk's
// dialogue pauses her that way while a visitor cuts in): what it paused must go on then too.
TEST(Realizer, AHighPriorityBlockEndedByBmlaInterruptResumesTheOthers) {
  Harness h;
  h.realizer().submit(bml("b1", kLongNod));
  h.run_until(1);
  h.realizer().submit(bml("listen", kLongNod), BmlPriority::Interrupt);
  h.run_until(3);
  EXPECT_EQ(h.realizer().state("b1"), BlockState::Paused);
  h.realizer().submit(bml("go_on", "", R"(xmlns:bmla="http://www.asap-project.org/bmla" bmla:interrupt="listen")"), BmlPriority::Merge);
  EXPECT_EQ(h.realizer().state("b1"), BlockState::Running);
  h.run_to_end();
  EXPECT_NEAR(h.time_of("blockProgress", "listen:end"), 3, kMs);
  EXPECT_NEAR(h.time_of("blockProgress", "b1:end"), 12, kMs);  // shifted by the 2 s pause
}

TEST(Realizer, SecondHighPriorityBlockIsRefused) {
  Harness h;
  h.realizer().submit(bml("u1", kLongNod), BmlPriority::Interrupt);
  EXPECT_TRUE(h.realizer().submit(bml("u2", kNod), BmlPriority::Interrupt).empty());
  EXPECT_TRUE(h.has_warning("IMPOSSIBLE_TO_SCHEDULE", "still running"));
}

TEST(Realizer, PauseAndResumeShiftTheTimeline) {
  Harness h;
  h.realizer().submit(bml("b1", kLongNod));
  h.run_until(1);
  h.realizer().pause();
  EXPECT_EQ(h.realizer().state("b1"), BlockState::Paused);
  EXPECT_FALSE(h.realizer().next_event_time());
  h.clock().set(TimePoint{} + from_seconds(3));
  h.realizer().update();
  h.realizer().resume();
  h.run_to_end();
  EXPECT_NEAR(h.time_of("blockProgress", "b1:end"), 12, kMs);
  EXPECT_EQ(h.count("syncPointProgress", "b1:nod:stroke"), 1);
}

TEST(Realizer, StopDeleteEndsRunningAndDropsWaitingBlocks) {
  Harness h;
  h.realizer().submit(bml("b1", kLongNod));
  h.realizer().submit(bml("b2", kNod, R"(composition="APPEND")"));
  h.run_until(1);
  h.realizer().stop_delete();
  h.run_to_end();
  EXPECT_NEAR(h.time_of("blockProgress", "b1:end"), 1, kMs);
  EXPECT_EQ(h.count("blockProgress", "b2:start"), 0);
  EXPECT_TRUE(h.has_warning("IMPOSSIBLE_TO_SCHEDULE", "removed before it started"));
  EXPECT_TRUE(h.realizer().idle());
}

TEST(Realizer, InterruptOneBlockOrOneBehaviour) {
  Harness h;
  h.realizer().submit(bml("b1", kLongNod));
  h.realizer().submit(bml("b2", R"(<faceLexeme id="f" lexeme="SMILE" start="0" end="10"/><gesture id="g" lexeme="BEAT" start="0" end="4"/>)"));
  h.run_until(1);
  EXPECT_TRUE(h.realizer().interrupt_block("b1"));
  EXPECT_FALSE(h.realizer().interrupt_block("nope"));
  EXPECT_TRUE(h.realizer().interrupt_behaviour("b2", "f"));
  EXPECT_FALSE(h.realizer().interrupt_behaviour("b2", "f"));  // already stopped
  h.run_to_end();
  EXPECT_NEAR(h.time_of("blockProgress", "b1:end"), 1, kMs);
  EXPECT_EQ(h.count("syncPointProgress", "b2:f:end"), 0);
  EXPECT_EQ(h.count("syncPointProgress", "b2:g:end"), 1);
  EXPECT_NEAR(h.time_of("blockProgress", "b2:end"), 4, kMs);  // ends with what is left
}

TEST(Realizer, BmlaInterruptBehaviourFromTheSharedTests) {
  Harness h;
  std::filesystem::path dir = shared_bml() / "bmlrealizertester/bml-1/asap/interrupt";
  h.realizer().submit(read_text(dir / "testlongspeechandnod.xml"));
  h.realizer().submit(read_text(dir / "testspeechinterrupt.xml"));
  h.run_to_end();
  EXPECT_NEAR(h.time_of("blockProgress", "bml1:end"), 2, kMs);
  EXPECT_NEAR(h.time_of("syncPointProgress", "bml2:speech1:start"), 2, kMs);
  EXPECT_EQ(h.count("syncPointProgress", "bml1:nod1:end"), 0);
}

TEST(Realizer, BmlaInterruptBlockAttribute) {
  Harness h;
  std::filesystem::path dir = shared_bml() / "bmlrealizertester/bml-1/asap/interruptblock";
  h.realizer().submit(read_text(dir / "testlongspeechandnod.xml"));
  h.run_until(1.5);
  h.realizer().submit(read_text(dir / "testinterruptbml1.xml"));
  h.run_to_end();
  EXPECT_NEAR(h.time_of("blockProgress", "bml1:end"), 1.5, kMs);
  EXPECT_EQ(h.count("blockProgress", "bml2:end"), 1);
}

TEST(Realizer, PreplannedBlockWaitsForBmlaActivate) {
  Harness h;
  std::filesystem::path dir = shared_bml() / "bmlrealizertester/bml-1/asap/activate";
  h.realizer().submit(read_text(dir / "testpreplannedspeech1.xml"));
  h.run_until(5);
  EXPECT_EQ(h.count("blockProgress", "bml1:start"), 0);
  EXPECT_EQ(h.realizer().state("bml1"), BlockState::Pending);
  h.realizer().submit(read_text(dir / "testactivate.xml"));
  h.run_to_end();
  double nod_end = h.time_of("syncPointProgress", "bml2:nod1:end");
  ASSERT_GT(nod_end, 5);
  EXPECT_NEAR(h.time_of("blockProgress", "bml1:start"), nod_end, kMs);
  EXPECT_EQ(h.count("blockProgress", "bml1:end"), 1);
}

TEST(Realizer, PreplanInterruptAndOnStartFromTheSharedTests) {
  Harness h;
  std::filesystem::path dir = shared_bml() / "bmlrealizertester/bml-1/asap/preplan";
  h.realizer().submit(read_text(dir / "testspeech1.xml"));
  h.realizer().submit(read_text(dir / "testspeechinterrupt.xml"));
  h.run_until(1);
  EXPECT_EQ(h.count("blockProgress", "bml2:start"), 0);
  h.realizer().submit(read_text(dir / "testnod.xml"));  // interrupts bml1, starts bml2 with itself
  h.run_to_end();
  EXPECT_NEAR(h.time_of("blockProgress", "bml1:end"), 1, kMs);
  EXPECT_NEAR(h.time_of("blockProgress", "bml3:start"), 1, kMs);
  EXPECT_NEAR(h.time_of("blockProgress", "bml2:start"), 1, kMs);
  EXPECT_EQ(h.count("syncPointProgress", "bml2:speech1:end"), 1);
}

TEST(Realizer, ActivateThroughTheApi) {
  Harness h;
  h.realizer().submit(bml("held", kNod, R"(xmlns:bmla="http://www.asap-project.org/bmla" bmla:preplan="true")"));
  h.run_until(2);
  EXPECT_FALSE(h.realizer().activate("nope"));
  EXPECT_TRUE(h.realizer().activate("held"));
  EXPECT_FALSE(h.realizer().activate("held"));  // already going
  h.run_to_end();
  EXPECT_NEAR(h.time_of("blockProgress", "held:start"), 2, kMs);
}

TEST(Realizer, BodyPartConflictNewcomerLoses) {
  Harness h;
  h.realizer().submit(bml("b1", kLongNod));
  h.run_until(1);
  h.realizer().submit(bml("b2", kNod + R"(<gesture id="g" lexeme="BEAT"/>)"));
  h.run_to_end();
  EXPECT_TRUE(h.has_warning("IMPOSSIBLE_TO_SCHEDULE", "the head is busy with b1:nod"));
  EXPECT_EQ(h.count("syncPointProgress", "b2:nod:start"), 0);
  EXPECT_EQ(h.count("syncPointProgress", "b2:g:end"), 1);  // the arm was free
  EXPECT_EQ(h.count("blockProgress", "b2:end"), 1);
  EXPECT_EQ(h.count("syncPointProgress", "b1:nod:end"), 1);
}

TEST(Realizer, BodyPartConflictRequiredNewcomerWins) {
  Harness h;
  h.realizer().submit(bml("b1", kLongNod));
  h.run_until(1);
  h.realizer().submit(bml("b2", "<required>" + kNod + "</required>"));
  h.run_to_end();
  EXPECT_TRUE(h.has_warning("IMPOSSIBLE_TO_SCHEDULE", "b1:nod stopped"));
  EXPECT_EQ(h.count("syncPointProgress", "b1:nod:end"), 0);
  EXPECT_EQ(h.count("syncPointProgress", "b2:nod:end"), 1);
  EXPECT_NEAR(h.time_of("blockProgress", "b1:end"), 1, kMs);  // nothing left in b1
}

TEST(Realizer, DifferentHandsDoNotConflict) {
  Harness h;
  h.realizer().submit(bml("b1", R"(<gesture id="g" lexeme="BEAT" mode="LEFT_HAND"/>)"));
  h.realizer().submit(bml("b2", R"(<gesture id="g" lexeme="BEAT" mode="RIGHT_HAND"/>)"));
  h.run_to_end();
  EXPECT_FALSE(h.has_warning("IMPOSSIBLE_TO_SCHEDULE"));
  EXPECT_EQ(h.count("syncPointProgress", "b2:g:end"), 1);
}

TEST(Realizer, BadInputGivesWarningsAndTheRealizerKeepsRunning) {
  Harness h;
  h.realizer().submit("<bml id=\"x\"><head id=\"h\"", BmlPriority::Normal, "broken.xml");
  EXPECT_TRUE(h.has_warning("PARSING_FAILURE", "broken.xml:1:"));
  h.realizer().submit(bml("b1", R"(<dance id="d"/>)"));
  EXPECT_TRUE(h.has_warning("BEHAVIOR_TYPE_NOT_SUPPORTED", "dance"));
  h.realizer().submit(bml("b2", R"(<head id="h" lexeme="NOD" start="ghost:end"/>)"));
  EXPECT_TRUE(h.has_warning("NO_SUCH_TARGET", "ghost"));
  h.realizer().submit(bml("b3", R"(<head id="h" lexeme="NOD" start="3" end="1"/>)"));
  EXPECT_TRUE(h.has_warning("IMPOSSIBLE_TO_SCHEDULE", "h dropped"));
  h.realizer().submit(R"(<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0"><head id="h" lexeme="NOD"/></bml>)");
  EXPECT_TRUE(h.has_warning("PARSING_FAILURE", "without an id"));
  h.realizer().submit(bml("ok", kNod));
  h.run_to_end();
  for (const char* id : {"b1", "b2", "b3", "ok"}) EXPECT_EQ(h.count("blockProgress", std::string(id) + ":end"), 1) << id;
}

TEST(Realizer, SameBlockIdWhileActiveIsRefused) {
  Harness h;
  h.realizer().submit(bml("b1", kLongNod));
  EXPECT_TRUE(h.realizer().submit(bml("b1", kNod)).empty());
  EXPECT_TRUE(h.has_warning("CANNOT_CREATE_BEHAVIOR", "still active"));
  h.run_to_end();
  h.realizer().submit(bml("b1", kNod));  // fine once the first has ended
  h.run_to_end();
  EXPECT_EQ(h.count("blockProgress", "b1:end"), 2);
}

TEST(Realizer, PlayElementRunsWithoutFeedback) {
  Harness h;
  EXPECT_TRUE(h.realizer().play_element(R"(<head id="n" lexeme="NOD"/>)"));
  EXPECT_FALSE(h.realizer().play_element(R"(<head id="n")"));
  h.run_until(0.1);
  ASSERT_EQ(h.realizer().active_behaviours().size(), 1u);
  EXPECT_EQ(h.realizer().active_behaviours()[0].type, BehaviourType::Head);
  h.run_to_end();
  EXPECT_TRUE(h.feedback.empty());
  EXPECT_TRUE(h.realizer().idle());
}

TEST(Realizer, EmitEventsFire) {
  Harness h;
  h.realizer().submit(bml("b1", R"(<gesture id="g1" lexeme="BEAT"/><emit id="e1" start="g1:end"><event id="ev">done</event></emit>)"));
  h.run_to_end();
  auto emits = h.of_kind("emit");
  ASSERT_EQ(emits.size(), 1u);
  EXPECT_NEAR(emits[0].global_time, 1.0, kMs);
  EXPECT_NE(emits[0].xml.find(">done</emit>"), std::string::npos) << emits[0].xml;
}

TEST(Realizer, ObserversCanBeRemoved) {
  Harness h;
  int seen = 0;
  int handle = h.realizer().add_observer([&](const Feedback&) { ++seen; });
  h.realizer().submit(bml("b1", kNod));
  h.realizer().remove_observer(handle);
  int before = seen;
  h.run_to_end();
  EXPECT_GT(before, 0);
  EXPECT_EQ(seen, before);
}

TEST(Realizer, RequestsAndFeedbackOnTheBus) {
  VirtualClock clock{TimePoint{}};
  EstimatedSpeechTiming speech;
  LocalBus bus;
  Realizer realizer(clock, speech, RealizerOptions{"dubravka", TimePoint{}, {}});
  realizer.attach(bus);
  std::vector<RealizerFeedback> received;
  SubscribeOptions options;
  options.delivery = Delivery::Inline;
  auto sub = bus.subscribe("realizer.*", [&](const Message& m) {
    if (auto* f = m.get<RealizerFeedback>()) received.push_back(*f);
  }, options);
  BmlRequest request;
  request.xml = bml("b1", kNod);
  bus.publish(make_message(request, "dialogue", clock.now(), clock));
  while (auto next = realizer.next_event_time()) {
    clock.set(*next);
    realizer.update();
  }
  bus.shutdown();
  ASSERT_FALSE(received.empty());
  EXPECT_EQ(received.front().kind, "predictionFeedback");
  EXPECT_EQ(received.back().kind, "blockProgress");
  EXPECT_EQ(received.back().id, "b1:end");
}

// Every shared script, run alone: the feedback rules of the BML 1.0 summary hold.
TEST(Realizer, EverySharedScriptGivesWellFormedFeedback) {
  int files = 0;
  for (const char* dir : {"openbmlparser", "bmlrealizertester", "asap_examples"}) {
    for (const auto& entry : std::filesystem::recursive_directory_iterator(shared_bml() / dir)) {
      if (entry.path().extension() != ".xml") continue;
      ++files;
      SCOPED_TRACE(entry.path().string());
      std::string text = read_text(entry.path());
      Planned plan = plan_text(text);
      Harness h;
      h.realizer().submit(text, BmlPriority::Normal, entry.path().string());
      h.run_to_end();
      // A preplanned block sent alone waits for an activation that never comes.
      bool held = std::any_of(plan.blocks.begin(), plan.blocks.end(), [](const PlannedBlock& b) { return b.source.preplan && !b.failed; });
      EXPECT_EQ(h.realizer().idle(), !held);
      std::set<std::string> seen;
      std::map<std::string, double> last_time;
      double last_global = 0;
      for (const Feedback& f : h.feedback) {
        if (f.kind != "blockProgress" && f.kind != "syncPointProgress") continue;
        EXPECT_TRUE(seen.insert(f.id).second) << "duplicate " << f.id;
        EXPECT_GE(f.global_time, last_global - 1e-9) << f.id;
        last_global = f.global_time;
      }
      for (const PlannedBlock& b : plan.blocks) {
        if (b.failed) continue;
        if (b.source.preplan) {
          EXPECT_EQ(h.count("blockProgress", b.id() + ":start"), 0) << b.id();
          continue;
        }
        EXPECT_EQ(h.count("blockProgress", b.id() + ":start"), 1) << b.id();
        EXPECT_EQ(h.count("blockProgress", b.id() + ":end"), 1) << b.id();
        // Each behaviour's default and speech sync points, once each, in canonical order.
        for (const PlannedBehaviour& pb : b.behaviours) {
          std::vector<std::string> expected, got;
          for (const PlannedSync& s : pb.syncs)
            if (s.reported) expected.push_back(b.id() + ":" + pb.id() + ":" + s.name);
          std::string prefix = b.id() + ":" + pb.id() + ":";
          for (const Feedback& f : h.feedback)
            if (f.kind == "syncPointProgress" && f.id.rfind(prefix, 0) == 0) got.push_back(f.id);
          bool interrupted_by_design = entry.path().string().find("interrupt") != std::string::npos;
          if (!interrupted_by_design) {
            EXPECT_EQ(got, expected) << pb.id();
          }
        }
      }
    }
  }
  EXPECT_GT(files, 90);
}

}  // namespace
}  // namespace dubravka::realizer::test
