// Script reloading: the author saves the script while the kiosk runs. A good script waits until nobody
// is mid-sentence and then takes over; a broken one is refused with every problem named, the fault is
// on the bus, and the old script keeps running until a good one is saved.
#include <gtest/gtest.h>

#include <fstream>
#include <mutex>
#include <sstream>

#include "dubravka/core/health_messages.hpp"
#include "dubravka/core/local_bus.hpp"
#include "dubravka/core/perception_messages.hpp"
#include "dubravka/kiosk/kiosk.hpp"
#include "dubravka/kiosk/script_watch.hpp"
#include "ops_support.hpp"

using namespace dubravka;
using namespace dubravka::kiosk;
using namespace std::chrono_literals;

namespace {

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Saves `text` as the author's editor would, with a later modification time.
void save(const std::filesystem::path& p, const std::string& text) {
  const auto before = std::filesystem::exists(p) ? std::filesystem::last_write_time(p) : std::filesystem::file_time_type::clock::now();
  std::ofstream(p) << text;
  std::filesystem::last_write_time(p, before + 2s);
}

Users visitor(bool present) {
  Users u;
  u.count = present ? 1 : 0;
  u.event = present ? "arrival" : "departure";
  u.area = "left";
  u.users = {{"left", present, "agent", present ? 1 : -1}, {"right", false, "", -1}};
  return u;
}

class ScriptReload : public ::testing::Test {
 protected:
  ScriptReload() : clock_(TimePoint(0s)) {
    script_ = test::ops_dir("script_reload") / "tour.aiml";
    original_ = read(test::kTests / "../scripts/dubrovnik.aiml");
    save(script_, original_);
    KioskOptions options;
    options.script = script_;
    options.timing = "estimated";
    kiosk_ = std::make_unique<Kiosk>(bus_, clock_, options);
    watcher_ = std::make_unique<ScriptWatcher>(*kiosk_, bus_, clock_, script_);
    SubscribeOptions so;
    so.delivery = Delivery::Inline;
    sub_ = bus_.subscribe(std::string(Fault::kType), [this](const Message& m) {
      std::lock_guard lock(mutex_);
      faults_.push_back(*m.get<Fault>());
    }, so);
  }
  ~ScriptReload() override {
    watcher_.reset();
    kiosk_.reset();
  }
  void send(Users u) { bus_.publish(make_message(std::move(u), "test", clock_.now(), clock_)); }
  void run_for(double seconds) {
    for (int i = 0; i < seconds * 10; ++i) {
      clock_.advance(100ms);
      watcher_->poll();
      kiosk_->tick();
    }
  }
  std::string last_line() const {
    const auto lines = kiosk_->spoken();
    return lines.empty() ? "" : lines.back().utterance.text;
  }

  LocalBus bus_;
  VirtualClock clock_;
  std::filesystem::path script_;
  std::string original_;
  std::unique_ptr<Kiosk> kiosk_;
  std::unique_ptr<ScriptWatcher> watcher_;
  Subscription sub_;
  std::mutex mutex_;
  std::vector<Fault> faults_;
};

TEST_F(ScriptReload, AGoodScriptTakesOverWhenNobodyIsMidSentence) {
  send(visitor(true));
  run_for(1);
  ASSERT_NE(last_line().find("Hello and welcome to Dubrovnik!"), std::string::npos) << last_line();
  ASSERT_FALSE(kiosk_->realizer_idle()) << "the welcome should still be playing";
  std::string edited = original_;
  const std::string old_greeting = "Hello and welcome to Dubrovnik!";
  edited.replace(edited.find(old_greeting), old_greeting.size(), "Greetings from the edited script!");
  save(script_, edited);
  run_for(1.5);
  EXPECT_EQ(watcher_->staged(), 1);
  EXPECT_EQ(watcher_->swapped(), 0) << "it took over while she was speaking";
  EXPECT_TRUE(kiosk_->script_pending());
  run_for(30);  // the welcome ends: an idle moment
  EXPECT_EQ(watcher_->swapped(), 1);
  EXPECT_FALSE(kiosk_->script_pending());
  send(visitor(false));
  run_for(3);
  send(visitor(true));
  run_for(1);
  EXPECT_NE(last_line().find("Greetings from the edited script!"), std::string::npos) << last_line();
}

TEST_F(ScriptReload, ABrokenScriptIsRefusedWithEveryProblemAndTheOldOneRuns) {
  std::string broken = original_;
  broken.replace(broken.find("</category>"), 11, "</categry>");  // a misspelt closing tag
  save(script_, broken);
  run_for(1.5);
  EXPECT_EQ(watcher_->refused(), 1);
  EXPECT_FALSE(kiosk_->script_pending());
  {
    std::lock_guard lock(mutex_);
    ASSERT_EQ(faults_.size(), 1u);
    EXPECT_EQ(faults_[0].stage, "script");
    EXPECT_TRUE(faults_[0].active);
    // file:line:column of the problem, in what goes to the event log.
    EXPECT_NE(faults_[0].detail.find(script_.string() + ":"), std::string::npos) << faults_[0].detail;
    EXPECT_NE(faults_[0].detail.find("the running script stays"), std::string::npos) << faults_[0].detail;
  }
  // The old script still answers.
  send(visitor(true));
  run_for(1);
  EXPECT_NE(last_line().find("Hello and welcome to Dubrovnik!"), std::string::npos) << last_line();
  // The author fixes it: the fault ends.
  save(script_, original_ + "\n");
  run_for(1.5);
  EXPECT_EQ(watcher_->staged(), 1);
  std::lock_guard lock(mutex_);
  ASSERT_EQ(faults_.size(), 2u);
  EXPECT_FALSE(faults_[1].active);
}

// A kiosk that runs for months keeps the latest lines only (keep_lines); they stay numbered in order.
TEST(KioskTranscript, KeepsTheLatestLinesNumberedInOrder) {
  VirtualClock clock(TimePoint(0s));
  LocalBus bus;
  KioskOptions options;
  options.script = test::kTests / "../scripts/dubrovnik.aiml";
  options.timing = "estimated";
  options.keep_lines = 2;
  Kiosk kiosk(bus, clock, options);
  for (int i = 0; i < 3; ++i) {
    bus.publish(make_message(visitor(true), "test", clock.now(), clock));
    for (int k = 0; k < 300 && kiosk.spoken_count() <= std::size_t(i); ++k) {
      clock.advance(100ms);
      kiosk.tick();
    }
    bus.publish(make_message(visitor(false), "test", clock.now(), clock));
    for (int k = 0; k < 300; ++k) {
      clock.advance(100ms);
      kiosk.tick();
    }
  }
  const std::size_t count = kiosk.spoken_count();
  ASSERT_GE(count, 3u);
  EXPECT_EQ(kiosk.spoken().size(), 2u);
  std::size_t next = 0;
  const auto all = kiosk.spoken_from(0, &next);  // the first ones are no longer kept
  EXPECT_EQ(next, count);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(kiosk.spoken_from(count - 1).size(), 1u);
  EXPECT_EQ(kiosk.spoken_from(count - 1).front().utterance.text, all.back().utterance.text);
  EXPECT_TRUE(kiosk.spoken_from(count).empty());
}

}  // namespace
