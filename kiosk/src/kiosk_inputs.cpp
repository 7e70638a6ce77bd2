#include "dubravka/kiosk/kiosk_inputs.hpp"

#include <spdlog/spdlog.h>

#include "dubravka/asr/pipeline.hpp"
#include "dubravka/perception/face_detector.hpp"
#include "dubravka/perception/pipeline.hpp"
#include "dubravka/perception/user_areas.hpp"

namespace dubravka::kiosk {

struct KioskInputs::Stages {
  std::vector<std::unique_ptr<perception::PerceptionPipeline>> cameras;
  std::vector<Subscription> subscriptions;
  std::unique_ptr<asr::AsrPipeline> asr;
};

KioskInputs::KioskInputs(Bus& bus, Clock& clock, const std::vector<CameraSpec>& cameras,
                         const std::vector<MicrophoneSpec>& microphones, KioskInputOptions options)
    : stages_(std::make_unique<Stages>()) {
  if (options.perception && !cameras.empty()) {
    perception::PipelineConfig config;
    config.faces = options.faces;
    // One landmark model (about 100 MB) for all cameras.
    std::shared_ptr<const perception::LandmarkModel> landmarks;
    if (options.faces) landmarks = std::make_shared<const perception::LandmarkModel>();
    if (cameras.size() > 1)
      spdlog::warn("kiosk: {} cameras: each reports its own users (no fusion across cameras yet)", cameras.size());
    for (const CameraSpec& camera : cameras) {
      std::vector<UserArea> areas = camera.areas;
      if (areas.empty()) areas = perception::default_areas(camera.width, camera.height);
      auto pipeline = std::make_unique<perception::PerceptionPipeline>(camera.id, areas, config, landmarks);
      stages_->subscriptions.push_back(
          pipeline->attach(bus, clock, options.deterministic ? Delivery::Inline : Delivery::Queued));
      stages_->cameras.push_back(std::move(pipeline));
    }
  }
  if (options.asr && !microphones.empty()) {
    asr::AsrOptions asr_options;
    asr_options.decode_inline = options.deterministic;
    stages_->asr = std::make_unique<asr::AsrPipeline>(bus, clock, asr_options);
    for (const MicrophoneSpec& mic : microphones) stages_->asr->add_microphone(mic.id, mic.area);
  }
}

KioskInputs::~KioskInputs() {
  for (auto& s : stages_->subscriptions) s.unsubscribe();
}

void KioskInputs::finish() {
  if (stages_->asr) stages_->asr->finish();
}

KioskInputStats KioskInputs::stats() const {
  KioskInputStats s;
  for (const auto& c : stages_->cameras) s.frames += c->times().frames;
  if (stages_->asr) {
    const asr::AsrStats a = stages_->asr->stats();
    s.utterances = a.utterances;
    s.recognized = a.recognized;
    s.unrecognized = a.unrecognized;
    s.collisions = a.collisions;
  }
  return s;
}

}  // namespace dubravka::kiosk
