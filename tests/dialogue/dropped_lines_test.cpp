// Lines that never reached the visitors (issue 17, multiparty behaviour): a line the realizer dropped
// before its first word is not counted as said, and a line cut off without the realizer's reports of
// sentence starts is resumed from the sentence that was cut, counted off at her pace; a line the realizer
// paused for a visitor was cut where it paused.
#include <optional>
#include <string>
#include <vector>

#include "dubravka/core/behaviour_messages.hpp"
#include "dubravka/core/local_bus.hpp"
#include "dubravka/core/perception_messages.hpp"
#include "dubravka/dialogue/bus_adapter.hpp"
#include "test_support.hpp"

namespace dubravka::dialogue::testing {
namespace {

// A stop, and an offer decided while it is told (its timer ran out): queued behind it in the realizer.
const std::string kQueued = aiml(R"(
  <category><d:event on="arrive"/><template><d:timer name="tell" after="0.1s"/><d:timer name="offer" after="1s"/></template></category>
  <category><d:event on="timer" name="tell"/><template>The walls are almost two kilometres long. They are high.</template></category>
  <category><d:event on="timer" name="offer"/><template><d:timer name="choice" after="5s"/>Would you like to hear something else?</template></category>
  <category><d:event on="timer" name="choice"/><template>Then let us go on.</template></category>
  <category><d:event on="finished"/><template d:if="Interrupted == true and InterruptedUnsaid == true"><d:resume/></template><template d:if="Interrupted == true">As I was saying: <d:resume/></template></category>)");

class DroppedLineTest : public ::testing::Test {
 protected:
  DroppedLineTest() : clock_(TimePoint{}), engine_(must_load(kQueued), clock_, options()) {
    SubscribeOptions now;
    now.delivery = Delivery::Inline;
    subs_.push_back(bus_.subscribe("dialogue.utterance", [this](const Message& m) { said_.push_back(*m.get<Utterance>()); }, now));
    adapter_ = std::make_unique<BusAdapter>(engine_, bus_, clock_);
  }
  ~DroppedLineTest() override {
    adapter_.reset();
    for (auto& s : subs_) s.unsubscribe();
  }
  EngineOptions options() {
    EngineOptions o;
    o.bus = &bus_;
    o.timers_after_speech = true;
    return o;
  }
  template <class T>
  void send(T value, double at) {
    clock_.set(TimePoint{} + from_seconds(at));
    bus_.publish(make_message(std::move(value), "test", clock_.now(), clock_));
    adapter_->poll();
  }
  // The realizer's feedback, as it words it (realizer/src/realizer_control.cpp, Realizer::end_now).
  void feedback(const std::string& kind, const std::string& block, const std::string& id, const std::string& xml, double at) {
    RealizerFeedback f;
    f.kind = kind;
    f.block = block;
    f.id = id;
    f.xml = xml;
    send(f, at);
  }
  void started(const std::string& block, double at) { feedback("syncPointProgress", block, block + ":speech1:start", "", at); }
  void ended(const std::string& block, double at) { feedback("blockProgress", block, block + ":end", "", at); }
  void removed(const std::string& block, const std::string& by, double at) {
    feedback("warningFeedback", block, block,
             "<warningFeedback id=\"" + block + "\" type=\"IMPOSSIBLE_TO_SCHEDULE\">block " + block +
                 " " + std::string(RealizerFeedback::kRemovedBeforeStarted) + ": replaced by " + by + "</warningFeedback>",
             at);
  }
  // Time passes to `t` s: the timers due by then run.
  void at(double t) {
    clock_.set(TimePoint{} + from_seconds(t));
    adapter_->poll();
  }
  // One visitor arrives at 1 s; the stop's timer runs out at 1.1 s.
  void one_visitor_arrives() {
    Users one;
    one.count = 1;
    one.users = {{"left", true, "agent", 1}, {"right", false, "", -1}};
    send(one, 1.0);
    at(1.1);
  }

  LocalBus bus_;
  VirtualClock clock_;
  Engine engine_;
  std::vector<Subscription> subs_;
  std::vector<Utterance> said_;
  std::unique_ptr<BusAdapter> adapter_;
};

TEST_F(DroppedLineTest, AQueuedLineAnotherBlockReplacedBeforeItBeganIsSaidLaterAndItsTimerWaitsForIt) {
  one_visitor_arrives();
  ASSERT_EQ(said_.size(), 1u);
  started("bml1", 1.2);
  at(2.0);  // the offer's timer: queued behind the stop
  ASSERT_EQ(said_.size(), 2u);
  EXPECT_EQ(said_[1].text, "Would you like to hear something else?");
  // Another block REPLACEs hers at 2.5 s: the stop ends, the offer never began.
  ended("bml1", 2.5);
  removed("bml2", "operator1", 2.5);
  ASSERT_EQ(said_.size(), 3u) << "the offer was dropped unsaid and counted as said";
  EXPECT_EQ(said_[2].text, "Would you like to hear something else?");  // as new: none of it was said
  const std::string again = said_[2].bml_id;
  // Its timer (5 s after the offer's end) did not run from the drop: it waits for the offer said again.
  at(9.0);
  EXPECT_EQ(said_.size(), 3u) << said_.back().text;
  started(again, 9.1);
  ended(again, 11.0);
  at(16.5);
  ASSERT_EQ(said_.size(), 4u);
  EXPECT_EQ(said_[3].text, "Then let us go on.");
}

TEST_F(DroppedLineTest, ABlockTheEngineReplacedItselfIsNotSaidTwice) {
  one_visitor_arrives();
  ASSERT_EQ(said_.size(), 1u);
  started("bml1", 1.2);
  ended("bml1", 1.5);
  removed("bml1", "bml9", 1.5);  // not queued any more: nothing to say again
  EXPECT_EQ(said_.size(), 1u) << said_.back().text;
}

// Without the realizer's reports (an events file, a realizer without sentence marks) the engine counts
// the sentences off at her pace from when the line began: "Seems you are not interested in this topic"
// (eight words, 2.8 s) cut 3 s in resumes the question, not the whole offer.
TEST(ResumedWithoutReports, FromTheSentenceCutOffByTheTimeItsWordsTake) {
  const std::string script = aiml(R"(
    <category><d:event on="attention" value="away"/><template>Seems you are not interested in this topic. Would you like to hear something else?</template></category>
    <category><pattern>WAIT</pattern><template>Yes?</template></category>
    <category><d:event on="finished"/><template d:if="InterruptedQuestion == true">As I was asking: <d:resume/></template></category>)");
  for (auto [into, resumed] : {std::pair{0.5, std::string("As I was asking: Seems you are not interested in this topic. Would you like to hear something else?")},
                               {1.5, std::string("As I was asking: Would you like to hear something else?")},
                               {3.0, std::string("As I was asking: Would you like to hear something else?")},
                               {6.0, std::string()}}) {
    Harness h(script);
    h.send(EventKind::Arrive, "left");
    ASSERT_EQ(h.send(EventKind::Attention, "left", "", "away").size(), 1u);
    h.advance(into);
    auto yes = h.send(EventKind::Speech, "left", "wait");
    ASSERT_EQ(yes.size(), 1u);
    auto after = h.send(EventKind::Finished, "", "", yes[0].utterance.bml_id);
    EXPECT_EQ(after.empty() ? std::string() : after[0].utterance.text, resumed) << "cut off " << into << " s in";
  }
}

// A line that waited behind another begins at that one's end, not at its decision.
TEST(ResumedWithoutReports, ALineQueuedBehindAnotherIsCountedFromThatOnesEnd) {
  const std::string script = aiml(R"(
    <category><d:event on="arrive"/><template><d:timer name="offer" after="1s"/>The walls are long.</template></category>
    <category><d:event on="timer" name="offer"/><template>Seems you are not interested in this topic. Would you like to hear something else?</template></category>
    <category><pattern>WAIT</pattern><template>Yes?</template></category>
    <category><d:event on="finished"/><template d:if="InterruptedQuestion == true">As I was asking: <d:resume/></template></category>)");
  Harness h(script);
  auto walls = h.send(EventKind::Arrive, "left");
  ASSERT_EQ(walls.size(), 1u);
  ASSERT_EQ(h.wait(1.0).size(), 1u);  // the offer, decided 1 s in, waits behind the walls
  h.advance(1.0);
  EXPECT_TRUE(h.send(EventKind::Finished, "", "", walls[0].utterance.bml_id).empty());  // the offer begins now
  h.advance(0.5);
  auto yes = h.send(EventKind::Speech, "left", "wait");
  ASSERT_EQ(yes.size(), 1u);
  auto after = h.send(EventKind::Finished, "", "", yes[0].utterance.bml_id);
  ASSERT_EQ(after.size(), 1u);
  EXPECT_EQ(after[0].utterance.text, "As I was asking: Seems you are not interested in this topic. Would you like to hear something else?");
}

const std::string kOffer = aiml(R"(
  <category><d:event on="attention" value="away"/><template>Seems you are not interested in this topic. Would you like to hear something else?</template></category>
  <category><pattern>WAIT</pattern><template>Yes?</template></category>
  <category><d:event on="finished"/><template d:if="InterruptedQuestion == true">As I was asking: <d:resume/></template></category>)");

// The offer begun at 0.2 s, paused by the realizer at 1.0 s (a visitor speaking over her: 0.8 s of its
// first sentence's 2.8 s said), his question answered at `answer`; it went on again at `resumed` if set.
std::string resumed_after_pause(double answer, std::optional<double> resumed) {
  Harness h(kOffer);
  h.send(EventKind::Arrive, "left");
  auto offer = h.send(EventKind::Attention, "left", "", "away");
  EXPECT_EQ(offer.size(), 1u);
  if (offer.empty()) return "";
  const std::string id = offer[0].utterance.bml_id;
  h.engine().progress(id, 0, TimePoint{} + from_seconds(0.2));
  h.engine().paused(id, true, TimePoint{} + from_seconds(1.0));
  if (resumed) h.engine().paused(id, false, TimePoint{} + from_seconds(*resumed));
  h.advance(answer);
  auto yes = h.send(EventKind::Speech, "left", "wait");
  EXPECT_EQ(yes.size(), 1u);
  if (yes.empty()) return "";
  auto after = h.send(EventKind::Finished, "", "", yes[0].utterance.bml_id);
  return after.empty() ? std::string() : after[0].utterance.text;
}

// The answer comes seconds after she stopped (his question's end, the recognizer's result): the cut is
// where she paused, or the first sentence counted as said and only the question would be asked again.
TEST(ResumedAfterAPause, TheLineWasCutWhereTheRealizerPausedIt) {
  EXPECT_EQ(resumed_after_pause(4.0, std::nullopt),
            "As I was asking: Seems you are not interested in this topic. Would you like to hear something else?");
}

// Paused 2 s and going on: 1.3 s of the first sentence said by 3.5 s (not 3.3 s).
TEST(ResumedAfterAPause, APauseThatEndedMovesTheSentencesTimes) {
  EXPECT_EQ(resumed_after_pause(3.5, 3.0),
            "As I was asking: Seems you are not interested in this topic. Would you like to hear something else?");
  EXPECT_EQ(resumed_after_pause(4.0, 3.0), "As I was asking: Would you like to hear something else?");
}

}  // namespace
}  // namespace dubravka::dialogue::testing
