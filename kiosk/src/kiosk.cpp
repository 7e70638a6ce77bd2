#include "dubravka/kiosk/kiosk.hpp"

#include <deque>
#include <map>
#include <mutex>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "dubravka/core/message_types.hpp"
#include "dubravka/core/perception_messages.hpp"
#include "dubravka/core/speech_messages.hpp"
#include "dubravka/dialogue/bus_adapter.hpp"
#include "dubravka/dialogue/engine.hpp"
#include "dubravka/dialogue/script.hpp"
#include "dubravka/kiosk/health.hpp"
#include "dubravka/realizer/motion/gesture.hpp"
#include "dubravka/realizer/realizer.hpp"
#include "dubravka/realizer/speech/speech_engine.hpp"
#include "dubravka/realizer/speech_timing.hpp"
#include "pose_stream.hpp"

namespace dubravka::kiosk {

struct Kiosk::Stages {
  Stages(Bus& bus, Clock& clock, const KioskOptions& options)
      : bus(bus),
        clock(clock),
        options(options),
        engine(options.dialogue ? std::make_unique<dialogue::Engine>(dialogue::require_usable_script(options.script), clock,
                                                                     engine_options(bus, options))
                                : nullptr),
        speech(speech_timing(options, speech_cache, warnings)),
        realizer(clock, *speech, realizer_options(options)) {
    // The realizer listens first, so BML that the dialogue sends on arrival is realized at once.
    if (options.realizer) attach_realizer();
    if (options.dialogue) attach_dialogue();
    if (options.realizer) attach_motion();
  }
  void attach_realizer() {
    realizer.attach(bus);
    if (options.timing != "estimated" || options.keep_audio || options.play_audio) {
      realizer::speech::Voice voice;
      voice.name = options.voice;
      player = std::make_unique<realizer::speech::SpeechPlayer>(
          realizer, realizer::speech::SpeechPlayer::Options{voice, mode_of(options.timing), options.keep_audio}, speech_cache);
      player->fail_utterances(options.fail_utterances);
      // The agent's voice on the bus: the ASR uses it to tell the loudspeaker from a visitor.
      player->attach(bus, clock);
      if (options.play_audio) {
        realizer::speech::AudioOutput::Options out;
        out.device = options.audio_device;
        output = std::make_unique<realizer::speech::AudioOutput>(out);
        std::string warning;
        if (!output->open(&warning)) warnings.push_back(warning);  // it says the agent goes on silently
        player->set_output(output.get());
      }
    }
  }
  void attach_dialogue() {
    SubscribeOptions now;
    now.name = "kiosk transcript";
    now.delivery = Delivery::Inline;
    subscriptions.push_back(bus.subscribe(
        std::string(types::kUtterance),
        [this](const Message& m) {
          if (const auto* u = m.get<Utterance>()) {
            std::lock_guard lock(mutex);
            spoken.push_back({m.origin, *u});
            if (this->options.keep_lines > 0 && spoken.size() > this->options.keep_lines) {
              spoken.pop_front();
              ++spoken_dropped;
            }
          }
        },
        now));
    adapter = resumed_adapter();
    watch_visitor_speech();
  }
  void attach_motion() {
    watch_speech_faults();
    watch_visits();
    // realizer.pose at a fixed rate whatever draws it (or nothing): what render draws and what the gaze
    // measure reads. Without the rig the kiosk goes on without poses.
    if (options.pose_fps > 0) {
      try {
        poses = std::make_unique<PoseStream>(bus, clock, realizer, player.get(), options.character, options.pose_fps);
      } catch (const std::exception& e) {
        warnings.push_back(std::string(e.what()) + " (no realizer.pose stream: nothing to draw, no gaze measure)");
      }
    }
  }
  ~Stages() {
    for (auto& s : subscriptions) s.unsubscribe();
  }

  // The adapter on the saved state when there is one that fits, else on a fresh start (named).
  std::unique_ptr<dialogue::BusAdapter> resumed_adapter() {
    if (!options.resume_dialogue.empty()) {
      dialogue::BusAdapterOptions o = adapter_options();
      try {
        o.resume = nlohmann::json::parse(options.resume_dialogue);
        return std::make_unique<dialogue::BusAdapter>(*engine, bus, clock, o);
      } catch (const std::exception& e) {  // a parse error or a state that does not fit: nothing changed
        warnings.push_back(std::string("the saved dialogue state cannot be used (") + e.what() +
                           "): the dialogue starts afresh");
      }
    }
    return std::make_unique<dialogue::BusAdapter>(*engine, bus, clock, adapter_options());
  }
  static dialogue::BusAdapterOptions adapter_options() {
    dialogue::BusAdapterOptions speaking;
    speaking.speaks = true;  // utterances when they play, one resumption per interruption, turn-taking
    return speaking;
  }
  static dialogue::EngineOptions engine_options(Bus& bus, const KioskOptions& options) {
    dialogue::EngineOptions o;
    o.seed = options.seed;
    (void)bus;  // the adapter publishes for the engine (BusAdapterOptions::speaks)
    o.timers_after_speech = true;  // the realizer reports every block's end
    return o;
  }
  static realizer::speech::TimingMode mode_of(const std::string& timing) {
    auto mode = realizer::speech::parse_timing_mode(timing);
    if (!mode) throw std::invalid_argument("unknown speech timing '" + timing + "' (exact, predicted, predicted+corrected, estimated)");
    return *mode;
  }
  static std::unique_ptr<realizer::SpeechTiming> speech_timing(const KioskOptions& options,
                                                               std::shared_ptr<realizer::speech::SpeechCache>& cache,
                                                               std::vector<std::string>& warnings) {
    cache = std::make_shared<realizer::speech::SpeechCache>();
    realizer::speech::Voice voice;
    voice.name = options.voice;
    return realizer::speech::make_speech_timing(mode_of(options.timing), voice, cache, &warnings);
  }
  realizer::RealizerOptions realizer_options(const KioskOptions& options) {
    realizer::RealizerOptions o;
    o.character = options.character;
    // Gesture durations from the lexicon the motion engine plays (the built-in table without it).
    try {
      lexicon = std::make_unique<realizer::motion::GestureLexicon>(
          realizer::motion::GestureLexicon::load(realizer::motion::GestureLexicon::default_path()));
      o.planner.defaults.gesture_phases = realizer::motion::lexicon_phases(*lexicon);
    } catch (const std::exception& e) {
      warnings.push_back(std::string(e.what()) + " (gesture durations from the built-in table)");
    }
    return o;
  }

  Bus& bus;
  Clock& clock;
  std::vector<std::string> warnings;
  std::shared_ptr<realizer::speech::SpeechCache> speech_cache;
  std::unique_ptr<realizer::motion::GestureLexicon> lexicon;
  KioskOptions options;
  std::unique_ptr<dialogue::Engine> engine;
  // Script reloading (script_watch.cpp): the next script, waiting for an idle moment.
  std::shared_ptr<const dialogue::Script> next_script;
  std::map<std::string, bool> visitor_speaking;
  std::filesystem::path next_script_file;
  std::function<void(const std::filesystem::path&)> script_swapped;
  void watch_visitor_speech();
  void watch_speech_faults();
  void watch_visits();
  void end_visit_when_idle();
  int visitors = 0;
  bool visit_ending = false;  // the last visitor has gone; she may still be saying goodbye
  int visits_ended = 0;
  double memory_released_mb = 0;
  bool speech_failing = false;  // a speech could not be synthesized and she has not been heard since
  bool swap_script_when_idle();
  std::unique_ptr<realizer::SpeechTiming> speech;
  realizer::Realizer realizer;
  std::unique_ptr<realizer::speech::SpeechPlayer> player;
  std::unique_ptr<realizer::speech::AudioOutput> output;
  std::unique_ptr<dialogue::BusAdapter> adapter;
  std::unique_ptr<PoseStream> poses;
  std::vector<Subscription> subscriptions;
  mutable std::mutex mutex;
  std::deque<SpokenLine> spoken;
  std::size_t spoken_dropped = 0;  // the oldest lines, no longer kept (keep_lines)
};

void Kiosk::Stages::watch_visitor_speech() {
  SubscribeOptions now;
  now.name = "kiosk visitor speech";
  now.delivery = Delivery::Inline;
  subscriptions.push_back(bus.subscribe(std::string(types::kSpeechActivity), [this](const Message& m) {
    if (const auto* a = m.get<SpeechActivity>()) {
      std::lock_guard lock(mutex);
      visitor_speaking[a->area] = a->speaking;
    }
  }, now));
}

void Kiosk::Stages::watch_visits() {
  SubscribeOptions now;
  now.name = "kiosk visits";
  now.delivery = Delivery::Inline;
  subscriptions.push_back(bus.subscribe(std::string(types::kUsers), [this](const Message& m) {
    if (const auto* u = m.get<Users>()) {
      std::lock_guard lock(mutex);
      if (visitors > 0 && u->count == 0) visit_ending = true;
      if (u->count > 0) visit_ending = false;
      visitors = u->count;
    }
  }, now));
}

// Once the visit has ended and she is silent: what the visit used and freed goes back to the system.
void Kiosk::Stages::end_visit_when_idle() {
  {
    std::lock_guard lock(mutex);
    if (!visit_ending) return;
  }
  if (!realizer.idle()) return;
  const double released = options.release_memory_after_visits ? release_free_memory() : 0;
  std::lock_guard lock(mutex);
  visit_ending = false;
  ++visits_ended;
  memory_released_mb += released;
}

// The realizer says when a speech could not be spoken; her voice on the bus again ends the fault.
void Kiosk::Stages::watch_speech_faults() {
  realizer.add_observer([this](const realizer::Feedback& f) {
    const std::string type = "type=\"" + std::string(realizer::warning::kSpeechFailed) + "\"";
    if (f.kind != "warningFeedback" || f.xml.find(type) == std::string::npos) return;
    const auto open = f.xml.find('>'), close = f.xml.rfind("</");
    const std::string text = open != std::string::npos && close > open ? f.xml.substr(open + 1, close - open - 1) : f.xml;
    {
      std::lock_guard lock(mutex);
      speech_failing = true;
    }
    report_fault(bus, clock, "speech", true, f.id + ": " + text + " (the dialogue goes on)");
  });
  SubscribeOptions now;
  now.name = "kiosk speech fault";
  now.delivery = Delivery::Inline;
  subscriptions.push_back(bus.subscribe(std::string(AgentAudio::kType), [this](const Message&) {
    {
      std::lock_guard lock(mutex);
      if (!speech_failing) return;
      speech_failing = false;
    }
    report_fault(bus, clock, "speech", false, "she is heard again");
  }, now));
}

// The staged script takes over once nobody is mid-sentence: the agent silent, no visitor speaking.
bool Kiosk::Stages::swap_script_when_idle() {
  {
    std::lock_guard lock(mutex);
    for (const auto& [area, speaking] : visitor_speaking)
      if (speaking) return false;
  }
  if (!realizer.idle()) return false;
  adapter.reset();  // the old engine hears nothing more
  engine = std::make_unique<dialogue::Engine>(std::move(next_script), clock, engine_options(bus, options));
  adapter = std::make_unique<dialogue::BusAdapter>(*engine, bus, clock, adapter_options());
  next_script.reset();
  if (script_swapped) script_swapped(next_script_file);
  return true;
}

Kiosk::Kiosk(Bus& bus, Clock& clock, KioskOptions options)
    : stages_(std::make_unique<Stages>(bus, clock, options)) {}

Kiosk::~Kiosk() {
  stages_.reset();
  release_free_memory();  // the dialogue, realizer and speech memory just freed (health.hpp)
}

void Kiosk::tick() {
  if (stages_->next_script) stages_->swap_script_when_idle();
  if (stages_->adapter) stages_->adapter->poll();
  if (stages_->options.realizer) stages_->realizer.update();
  if (stages_->player) stages_->player->send_echo();  // her voice to the echo reference as it plays
  if (stages_->poses) stages_->poses->advance();
  stages_->end_visit_when_idle();
}

void Kiosk::tick_on_frames() {
  SubscribeOptions now;
  now.name = "kiosk tick";
  now.delivery = Delivery::Inline;
  stages_->subscriptions.push_back(
      stages_->bus.subscribe(std::string(types::kCameraFrame), [this](const Message&) { tick(); }, now));
}

std::vector<SpokenLine> Kiosk::spoken() const {
  std::lock_guard lock(stages_->mutex);
  return {stages_->spoken.begin(), stages_->spoken.end()};
}

std::vector<SpokenLine> Kiosk::spoken_from(std::size_t first, std::size_t* next) const {
  std::lock_guard lock(stages_->mutex);
  if (next) *next = stages_->spoken_dropped + stages_->spoken.size();
  const std::size_t skip = first > stages_->spoken_dropped ? first - stages_->spoken_dropped : 0;
  if (skip >= stages_->spoken.size()) return {};
  return {stages_->spoken.begin() + static_cast<std::ptrdiff_t>(skip), stages_->spoken.end()};
}

std::size_t Kiosk::spoken_count() const {
  std::lock_guard lock(stages_->mutex);
  return stages_->spoken_dropped + stages_->spoken.size();
}

std::vector<std::int16_t> Kiosk::agent_audio(int* sample_rate) const {
  if (!stages_->player) return {};
  realizer::speech::AudioBuffer audio = stages_->player->timeline();
  if (sample_rate) *sample_rate = audio.sample_rate;
  return std::move(audio.samples);
}

std::vector<std::string> Kiosk::warnings() const {
  std::vector<std::string> all = stages_->warnings;
  if (stages_->player)
    for (auto& w : stages_->player->warnings()) all.push_back(w);
  return all;
}

std::string Kiosk::dialogue_state() const { return stages_->engine ? stages_->engine->state() : std::string(); }

std::string Kiosk::dialogue_snapshot() const { return stages_->adapter ? stages_->adapter->save().dump() : std::string(); }

bool Kiosk::realizer_idle() const { return stages_->realizer.idle(); }

int Kiosk::visits_ended() const {
  std::lock_guard lock(stages_->mutex);
  return stages_->visits_ended;
}

double Kiosk::memory_released_mb() const {
  std::lock_guard lock(stages_->mutex);
  return stages_->memory_released_mb;
}

void Kiosk::stage_script(const std::filesystem::path& file) {
  stages_->next_script = dialogue::require_usable_script(file);  // throws InputError: nothing changes
  stages_->next_script_file = file;
}

bool Kiosk::script_pending() const { return stages_->next_script != nullptr; }

void Kiosk::on_script_swapped(std::function<void(const std::filesystem::path&)> callback) {
  stages_->script_swapped = std::move(callback);
}

}  // namespace dubravka::kiosk
