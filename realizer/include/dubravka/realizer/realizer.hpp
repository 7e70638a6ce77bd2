#pragma once
// The realizer's control API: RealActor's player commands over BML 1.0 blocks.
//
// Blocks are planned when they arrive and then run on the Clock: update() (called every frame, or
// whenever next_event_time() is reached on a virtual clock) reports what has become due. Normal
// blocks follow their composition (MERGE, APPEND, REPLACE, APPEND-AFTER(...)); Merge-priority blocks
// always merge; Interrupt-priority blocks pause everything else, and what they paused resumes when
// they end. Feedback goes to observers and, once attach()ed, to the bus as realizer.feedback.
//
// globalTime in feedback is the planned time of the event on the realizer's time base (seconds since
// `epoch`), so it does not depend on the frame rate; it is delivered at the first update() at or after it.
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dubravka/core/behaviour_messages.hpp"
#include "dubravka/core/bus.hpp"
#include "dubravka/core/clock.hpp"
#include "dubravka/realizer/feedback.hpp"
#include "dubravka/realizer/planner.hpp"
#include "dubravka/realizer/speech_timing.hpp"

namespace dubravka::realizer {

enum class BlockState { Pending, Running, Paused, Done };

struct RealizerOptions {
  std::string character = "dubravka";  // characterId when a block names none
  std::optional<TimePoint> epoch;       // time base of globalTime; default: the clock at construction
  PlannerOptions planner;
  // A merging behaviour whose body part is busy is moved later by up to this many seconds, when nothing
  // else in its block is synchronised with it; otherwise (or if it would have to wait longer) it is dropped.
  double max_retime = 2.0;
};

// A behaviour that is running now, for the animation and speech engines (issues 4 and 5).
struct ActiveBehaviour {
  std::string block;
  std::string id;
  BehaviourType type;
  std::map<std::string, std::string> attributes;
  std::vector<PlannedSync> syncs;  // global seconds
  std::vector<std::string> body_parts;
};

using FeedbackObserver = std::function<void(const Feedback&)>;

class Realizer {
 public:
  Realizer(Clock& clock, const SpeechTiming& speech, RealizerOptions options = {});
  ~Realizer();
  Realizer(const Realizer&) = delete;
  Realizer& operator=(const Realizer&) = delete;

  // Parses and schedules every block of a document (runBMLContent / mergeBMLContent /
  // runPriorityBMLContent). Returns the ids of the blocks that were scheduled.
  std::vector<std::string> submit(std::string_view xml, BmlPriority priority = BmlPriority::Normal,
                                  std::string_view source = "<bml>");
  // One behaviour element without a block (playBMLElement): merged now, no feedback.
  bool play_element(std::string_view element_xml);

  void pause();        // every block except a high-priority one
  void resume();
  void stop_delete();  // ends every block except a high-priority one
  bool interrupt_block(const std::string& block);
  bool interrupt_behaviour(const std::string& block, const std::string& behaviour);
  // Starts a block that was sent with bmla:preplan="true" (also done by bmla:activate and bmla:onStart).
  bool activate(const std::string& block);

  void update();  // reports everything due at clock.now()
  std::optional<TimePoint> next_event_time() const;  // nullopt: nothing is waiting to happen
  bool idle() const;

  // `notices`: the observer also gets the blockPaused / blockResumed notices (feedback.hpp), in order
  // with the feedback, at the time the block stops and goes on (the speech player pauses her voice).
  int add_observer(FeedbackObserver observer, bool notices = false);
  void remove_observer(int handle);
  // Takes output.bml requests from the bus and publishes feedback there as realizer.feedback, each with
  // the event's planned time as its origin (a speech's start: its first audio sample), at most now.
  void attach(Bus& bus);

  // Issue 5 (speech). The spec of a behaviour of an active block (e.g. the words of a speech that has
  // just started); nullopt when there is none.
  std::optional<BehaviourSpec> behaviour_spec(const std::string& block, const std::string& behaviour) const;
  // The real word times of a speech behaviour have arrived (TTS events): the block is planned again
  // with them, and every sync point not yet reported moves to its new time (at the earliest now);
  // what has been reported stays. A predictionFeedback tells the new times. False: no such speech.
  bool retime_speech(const std::string& block, const std::string& behaviour, const SpeechTimes& actual);
  // A behaviour of a running block could not be carried out (its speech could not be synthesized): a
  // warningFeedback of `type` for block:behaviour goes out now. The block itself runs on as planned.
  void report_failure(const std::string& block, const std::string& behaviour, std::string_view type, const std::string& text);

  std::optional<BlockState> state(const std::string& block) const;
  std::vector<ActiveBehaviour> active_behaviours() const;
  double global_seconds(TimePoint t) const;

  struct Scheduled;

 private:
  ExternalSyncLookup external_syncs(const BlockSpec& spec, BmlPriority priority);
  void schedule(PlannedBlock plan, BmlPriority priority, bool silent);
  void resolve_body_conflicts(Scheduled& block);
  void end_now(Scheduled& block, const std::string& why);
  void stop_behaviour(Scheduled& block, std::size_t index);
  bool interrupts(const Scheduled& block, const std::string& target) const;
  void set_paused(Scheduled& block, bool user, const std::string& suspended_by);
  void set_unpaused(Scheduled& block, bool user, const std::string& suspended_by);
  void reschedule_appends();
  double chunk_point(const Scheduled& block) const;
  void interrupt_by(Scheduled& victim, const Scheduled& by, const PlannedBehaviour& interrupt);
  void take_over_from_chunks(Scheduled& block);
  bool activate_locked(const std::string& block);
  void predict(Scheduled& block);
  void process_due(TimePoint now);
  void emit(const Scheduled* block, Feedback feedback);
  void dispatch();
  Scheduled* find_active(const std::string& id);
  void prune_done();

  Clock& clock_;
  const SpeechTiming& speech_;
  RealizerOptions options_;
  TimePoint epoch_;
  mutable std::mutex mutex_;
  std::vector<std::unique_ptr<Scheduled>> blocks_;
  std::uint64_t next_seq_ = 0;
  std::uint64_t next_element_ = 0;
  std::vector<Feedback> pending_;
  std::map<int, std::pair<FeedbackObserver, bool>> observers_;  // with notices or not
  int next_observer_ = 0;
  std::vector<Subscription> subscriptions_;
};

}  // namespace dubravka::realizer
