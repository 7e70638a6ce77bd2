#include "dubravka/app/kiosk.hpp"

#include <mutex>

#include "dubravka/core/message_types.hpp"
#include "dubravka/dialogue/bus_adapter.hpp"
#include "dubravka/dialogue/engine.hpp"
#include "dubravka/dialogue/script.hpp"
#include "dubravka/realizer/realizer.hpp"
#include "dubravka/realizer/speech_timing.hpp"

namespace dubravka::app {

struct Kiosk::Stages {
  Stages(Bus& bus, Clock& clock, const KioskOptions& options)
      : bus(bus),
        clock(clock),
        engine(dialogue::require_usable_script(options.script), clock, engine_options(bus, options)),
        realizer(clock, speech, realizer_options(options)) {
    // The realizer listens first, so BML that the dialogue sends on arrival is realized at once.
    realizer.attach(bus);
    SubscribeOptions now;
    now.name = "kiosk transcript";
    now.delivery = Delivery::Inline;
    subscriptions.push_back(bus.subscribe(
        std::string(types::kUtterance),
        [this](const Message& m) {
          if (const auto* u = m.get<Utterance>()) {
            std::lock_guard lock(mutex);
            spoken.push_back({m.origin, *u});
          }
        },
        now));
    adapter = std::make_unique<dialogue::BusAdapter>(engine, bus, clock);
  }
  ~Stages() {
    for (auto& s : subscriptions) s.unsubscribe();
  }

  static dialogue::EngineOptions engine_options(Bus& bus, const KioskOptions& options) {
    dialogue::EngineOptions o;
    o.seed = options.seed;
    o.bus = &bus;
    return o;
  }
  static realizer::RealizerOptions realizer_options(const KioskOptions& options) {
    realizer::RealizerOptions o;
    o.character = options.character;
    return o;
  }

  Bus& bus;
  Clock& clock;
  realizer::EstimatedSpeechTiming speech;  // issue 5 replaces it with espeak-ng's own timing
  dialogue::Engine engine;
  realizer::Realizer realizer;
  std::unique_ptr<dialogue::BusAdapter> adapter;
  std::vector<Subscription> subscriptions;
  mutable std::mutex mutex;
  std::vector<SpokenLine> spoken;
};

Kiosk::Kiosk(Bus& bus, Clock& clock, KioskOptions options)
    : stages_(std::make_unique<Stages>(bus, clock, options)) {}

Kiosk::~Kiosk() = default;

void Kiosk::tick() {
  stages_->adapter->poll();
  stages_->realizer.update();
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
  return stages_->spoken;
}

std::string Kiosk::dialogue_state() const { return stages_->engine.state(); }

bool Kiosk::realizer_idle() const { return stages_->realizer.idle(); }

}  // namespace dubravka::app
