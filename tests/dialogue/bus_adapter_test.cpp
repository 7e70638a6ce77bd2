// The dialogue on the bus: perception and ASR payloads in, BML and grammars out, with the real
// Dubrovnik script.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "dubravka/core/behaviour_messages.hpp"
#include "dubravka/core/local_bus.hpp"
#include "dubravka/core/perception_messages.hpp"
#include "dubravka/core/speech_messages.hpp"
#include "dubravka/dialogue/bus_adapter.hpp"
#include "dubravka/dialogue/script.hpp"

namespace dubravka::dialogue {
namespace {

Users users_with(bool left, const std::string& left_attention, bool right = false) {
  Users u;
  u.count = (left ? 1 : 0) + (right ? 1 : 0);
  u.users = {{"left", left, left ? left_attention : "", left ? 1 : -1}, {"right", right, right ? "agent" : "", -1}};
  return u;
}

class BusAdapterTest : public ::testing::Test {
 protected:
  BusAdapterTest()
      : clock_(TimePoint{}),
        engine_(require_usable_script(DUBRAVKA_SCRIPTS_DIR "/dubrovnik.aiml"), clock_, options()) {
    SubscribeOptions now;
    now.delivery = Delivery::Inline;
    subs_.push_back(bus_.subscribe("output.bml", [this](const Message& m) { bml_.push_back(*m.get<BmlRequest>()); }, now));
    subs_.push_back(bus_.subscribe("dialogue.grammar",
                                   [this](const Message& m) { grammars_.push_back(*m.get<RecognitionGrammar>()); }, now));
    adapter_ = std::make_unique<BusAdapter>(engine_, bus_, clock_);
  }
  ~BusAdapterTest() override {
    adapter_.reset();
    for (auto& s : subs_) s.unsubscribe();
  }
  EngineOptions options() {
    EngineOptions o;
    o.bus = &bus_;
    return o;
  }
  template <class T>
  void send(T value, double at) {
    clock_.set(TimePoint{} + from_seconds(at));
    bus_.publish(make_message(std::move(value), "test", clock_.now(), clock_));
  }

  LocalBus bus_;
  VirtualClock clock_;
  Engine engine_;
  std::vector<Subscription> subs_;
  std::vector<BmlRequest> bml_;
  std::vector<RecognitionGrammar> grammars_;
  std::unique_ptr<BusAdapter> adapter_;
};

TEST_F(BusAdapterTest, PublishesTheGrammarOfTheFirstStateAtOnce) {
  ASSERT_EQ(grammars_.size(), 1u);
  EXPECT_EQ(grammars_[0].name, "Waiting");
  EXPECT_EQ(grammars_[0].name, engine_.state());
  EXPECT_NE(grammars_[0].jsgf.find("#JSGF"), std::string::npos);
}

TEST_F(BusAdapterTest, AnArrivalIsWelcomedOnceAndTheNewStateGrammarFollows) {
  send(users_with(true, "agent"), 10);
  ASSERT_EQ(bml_.size(), 1u);
  EXPECT_NE(bml_[0].xml.find("welcome to Dubrovnik"), std::string::npos);
  EXPECT_NE(bml_[0].xml.find("user.left"), std::string::npos);
  ASSERT_EQ(grammars_.size(), 2u);
  EXPECT_EQ(grammars_[1].name, "FirstTime");
  EXPECT_NE(grammars_[1].jsgf.find("yes"), std::string::npos);

  // Perception repeating the same picture is not a second arrival.
  send(users_with(true, "agent"), 10.5);
  EXPECT_EQ(bml_.size(), 1u);
  ASSERT_EQ(adapter_->events().size(), 1u);
  EXPECT_EQ(adapter_->events()[0].kind, EventKind::Arrive);
  EXPECT_EQ(adapter_->events()[0].time, TimePoint{} + from_seconds(10));
}

TEST_F(BusAdapterTest, RecognizedSpeechIsAnsweredToItsSpeaker) {
  send(users_with(true, "agent"), 10);
  SpeechRecognized yes;
  yes.area = "left";
  yes.text = "yes";
  send(yes, 14);
  ASSERT_EQ(bml_.size(), 2u);
  EXPECT_EQ(engine_.variable("Speaker"), "left");
  EXPECT_EQ(engine_.variable("SpeechInput"), "yes");
  EXPECT_NE(bml_[1].xml.find("user.left"), std::string::npos);
}

TEST_F(BusAdapterTest, LookingAtTheOtherVisitorLowersAttentionAndLookingBackRaisesIt) {
  send(users_with(true, "agent"), 10);
  send(users_with(true, "other"), 12);
  EXPECT_EQ(engine_.variable("UserAttention"), "low");
  // No face seen for a moment: the last judgement stands.
  send(users_with(true, ""), 13);
  EXPECT_EQ(engine_.variable("UserAttention"), "low");
  send(users_with(true, "agent"), 14);
  EXPECT_EQ(engine_.variable("UserAttention"), "high");
  auto events = adapter_->events();
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[1].kind, EventKind::Attention);
  EXPECT_EQ(events[1].value, "away");
  EXPECT_EQ(events[2].value, "toward");
}

TEST_F(BusAdapterTest, UnrecognizedSpeechCollisionAndBlockEndBecomeEvents) {
  send(users_with(true, "agent"), 10);
  SpeechUnrecognized what;
  what.area = "left";
  send(what, 12);
  send(SpeechCollision{0.8}, 13);
  RealizerFeedback end;
  end.kind = "blockProgress";
  end.block = "bml1";
  end.id = end.block + ":end";
  send(end, 20);
  RealizerFeedback sync;
  sync.kind = "syncPointProgress";
  sync.block = "bml1";
  sync.id = "bml1:speech1:start";
  send(sync, 21);
  auto events = adapter_->events();
  ASSERT_EQ(events.size(), 4u);
  EXPECT_EQ(events[1].kind, EventKind::Unrecognized);
  EXPECT_EQ(events[1].area, "left");
  EXPECT_EQ(events[2].kind, EventKind::Collision);
  EXPECT_EQ(events[3].kind, EventKind::Finished);
  EXPECT_EQ(events[3].value, "bml1");
  // "Pardon?" for the unrecognized speech, and something for the collision.
  EXPECT_GE(bml_.size(), 3u);
}

TEST_F(BusAdapterTest, ScriptTimersFireOnPoll) {
  send(users_with(true, "agent"), 10);
  const auto before = bml_.size();
  clock_.set(TimePoint{} + from_seconds(31));
  adapter_->poll();
  EXPECT_GT(bml_.size(), before);  // the 20 s answer timer started the tour anyway
}

// Her 20 s answer timer must not run out between the end of a visitor's speech and its recognition
// result (a live recognizer takes a while): until the result comes it is still the visitor's turn.
TEST_F(BusAdapterTest, TimersWaitForTheResultOfSpeechThatHasEnded) {
  send(users_with(true, "agent"), 10);
  const auto before = bml_.size();
  send(SpeechActivity{"left", "left", true}, 25);
  send(SpeechActivity{"left", "left", false}, 26);
  clock_.set(TimePoint{} + from_seconds(32.5));
  adapter_->poll();
  EXPECT_EQ(bml_.size(), before) << "the timer ran out while the visitor's speech was being recognized";
  send(SpeechIgnored{"left", 1.0, "non-speech"}, 33);  // a cough: no answer coming; the timer goes on
  clock_.set(TimePoint{} + from_seconds(36));
  adapter_->poll();
  EXPECT_EQ(bml_.size(), before) << "the timer lost the time the visitor held the turn";
  clock_.set(TimePoint{} + from_seconds(45));
  adapter_->poll();
  EXPECT_GT(bml_.size(), before);
}

TEST_F(BusAdapterTest, AResultThatNeverComesHoldsTheTimersTenSecondsAtMost) {
  send(users_with(true, "agent"), 10);
  const auto before = bml_.size();
  send(SpeechActivity{"left", "left", true}, 25);
  send(SpeechActivity{"left", "left", false}, 26);
  clock_.set(TimePoint{} + from_seconds(32.5));
  adapter_->poll();
  EXPECT_EQ(bml_.size(), before);
  clock_.set(TimePoint{} + from_seconds(36.5));
  adapter_->poll();  // 10.5 s without a result: given up
  clock_.set(TimePoint{} + from_seconds(50));
  adapter_->poll();
  EXPECT_GT(bml_.size(), before);
}

// Side talk: said while its speaker faces the other visitor, a line is addressed to him, not to her.
TEST_F(BusAdapterTest, SpeechSaidFacingTheOtherVisitorIsNotAnsweredAndSpeechFacingHerIs) {
  auto both = [](const std::string& left_attention) {
    Users u;
    u.count = 2;
    u.users = {{"left", true, left_attention, 1}, {"right", true, left_attention, 2}};
    return u;
  };
  auto said = [this](std::size_t from, const std::string& text) {
    for (std::size_t k = from; k < bml_.size(); ++k)
      if (bml_[k].xml.find(text) != std::string::npos) return true;
    return false;
  };
  send(both("agent"), 10);
  send(both("other"), 20);  // they turn to each other
  const auto chat = bml_.size();
  send(both("other"), 22);
  send(SpeechActivity{"left", "left", true}, 22);
  send(both("other"), 23);
  send(SpeechActivity{"left", "left", false}, 24);
  SpeechRecognized line;
  line.area = "left";
  line.text = "we have to go now";
  send(line, 24.5);
  EXPECT_FALSE(said(chat, "Goodbye")) << "side talk was answered as a goodbye";
  // Facing her again, the same words are said to her.
  send(both("agent"), 26);
  const auto told = bml_.size();
  send(SpeechActivity{"left", "left", true}, 27);
  send(SpeechActivity{"left", "left", false}, 28.5);
  send(line, 29);
  EXPECT_TRUE(said(told, "Goodbye"));
}

}  // namespace
}  // namespace dubravka::dialogue
