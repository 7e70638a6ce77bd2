#include "dubravka/kiosk/kiosk_inputs.hpp"

#include <mutex>

#include <spdlog/spdlog.h>

#include "dubravka/asr/pipeline.hpp"
#include "dubravka/core/media.hpp"
#include "dubravka/core/message.hpp"
#include "dubravka/kiosk/health.hpp"
#include "dubravka/perception/camera_fusion.hpp"
#include "dubravka/perception/face_detector.hpp"
#include "dubravka/perception/pipeline.hpp"
#include "dubravka/perception/snapshot.hpp"
#include "dubravka/perception/user_areas.hpp"

namespace dubravka::kiosk {

struct KioskInputs::Stages {
  std::vector<std::unique_ptr<perception::PerceptionPipeline>> cameras;
  std::vector<Subscription> subscriptions;
  std::unique_ptr<asr::AsrPipeline> asr;
  // Two cameras or more: one picture of the users across them (each pipeline's own users stay inside).
  std::unique_ptr<perception::CameraFusion> fusion;
  std::mutex fusion_mutex;  // live cameras perceive on their own threads

  void publish_fused(const std::vector<Users>& changes, TimePoint origin, Bus& bus, const Clock& clock) {
    for (const Users& u : changes) bus.publish(make_message(u, "users", origin, clock));
  }
  void attach_fused(perception::PerceptionPipeline& p, Bus& bus, const Clock& clock, Delivery delivery);
  void attach_status(Bus& bus, const Clock& clock);
  // Frames on request (the frames themselves stay in this process); declared last, so gone first.
  std::unique_ptr<perception::SnapshotServer> snapshots;
};

void KioskInputs::Stages::attach_fused(perception::PerceptionPipeline& p, Bus& bus, const Clock& clock, Delivery delivery) {
  SubscribeOptions options;
  options.name = "perception." + p.camera();
  options.delivery = delivery;
  options.capacity = 2;
  options.overflow = Overflow::DropOldest;
  subscriptions.push_back(bus.subscribe(
      std::string(VideoFrame::kType),
      [this, &p, &bus, &clock](const Message& m) {
        const VideoFrame* frame = m.get<VideoFrame>();
        if (!frame || frame->camera != p.camera()) return;
        perception::PipelineOutput out = p.process(frame->image, m.origin);
        out.users.clear();  // this camera's view only: the fusion publishes the users
        p.publish(out, m.origin, bus, clock);
        std::lock_guard lock(fusion_mutex);
        publish_fused(fusion->update(p.camera(), p.users()), m.origin, bus, clock);
      },
      options));
}

// A camera that fails or ends leaves its areas to the others; one that comes back counts again.
void KioskInputs::Stages::attach_status(Bus& bus, const Clock& clock) {
  SubscribeOptions options;
  options.name = "camera fusion status";
  options.delivery = Delivery::Inline;
  subscriptions.push_back(bus.subscribe(
      std::string(SourceStatus::kType),
      [this, &bus, &clock](const Message& m) {
        const SourceStatus* s = m.get<SourceStatus>();
        if (!s || s->device.rfind("camera.", 0) != 0) return;
        const std::string id = s->device.substr(7);
        std::lock_guard lock(fusion_mutex);
        std::vector<Users> changes;
        if (s->state == SourceStatus::State::Failed || s->state == SourceStatus::State::Ended) {
          changes = fusion->stopped(id);
          std::string left;
          for (const auto& c : fusion->working()) left += (left.empty() ? "" : ", ") + c;
          spdlog::warn("kiosk: camera {} stopped ({}); users now seen by {}", id, s->detail.empty() ? "ended" : s->detail,
                       left.empty() ? std::string("no camera") : left);
        } else {
          changes = fusion->started(id);
        }
        publish_fused(changes, m.origin, bus, clock);
      },
      options));
}

KioskInputs::KioskInputs(Bus& bus, Clock& clock, const std::vector<CameraSpec>& cameras,
                         const std::vector<MicrophoneSpec>& microphones, KioskInputOptions options)
    : stages_(std::make_unique<Stages>()) {
  if (options.perception && !cameras.empty()) {
    perception::PipelineConfig config;
    config.faces = options.faces;
    // One landmark model (about 100 MB) for all cameras.
    std::shared_ptr<const perception::LandmarkModel> landmarks;
    if (options.faces) landmarks = std::make_shared<const perception::LandmarkModel>();
    const Delivery delivery = options.deterministic ? Delivery::Inline : Delivery::Queued;
    std::vector<std::pair<std::string, std::vector<std::string>>> views;
    for (const CameraSpec& camera : cameras) {
      std::vector<UserArea> areas = camera.areas;
      if (areas.empty()) areas = perception::default_areas(camera.width, camera.height);
      views.emplace_back(camera.id, std::vector<std::string>{});
      for (const auto& a : areas) views.back().second.push_back(a.name);
      stages_->cameras.push_back(std::make_unique<perception::PerceptionPipeline>(camera.id, areas, config, landmarks));
    }
    if (cameras.size() == 1) {
      stages_->subscriptions.push_back(stages_->cameras.front()->attach(bus, clock, delivery));
    } else {
      // Areas of the same name are the same place: a visitor seen by both cameras is one user.
      stages_->fusion = std::make_unique<perception::CameraFusion>(std::move(views));
      stages_->attach_status(bus, clock);
      for (auto& p : stages_->cameras) stages_->attach_fused(*p, bus, clock, delivery);
    }
    stages_->snapshots = std::make_unique<perception::SnapshotServer>(bus, clock);
  }
  if (options.asr && !microphones.empty()) {
    asr::AsrOptions asr_options;
    asr_options.decode_inline = options.deterministic;
    for (const std::string& s : options.recognizer_settings) asr::set_recognizer_option(asr_options.recognizer, s);
    stages_->asr = std::make_unique<asr::AsrPipeline>(bus, clock, asr_options);
    for (const MicrophoneSpec& mic : microphones) stages_->asr->add_microphone(mic.id, mic.area);
  }
}

KioskInputs::~KioskInputs() {
  for (auto& s : stages_->subscriptions) s.unsubscribe();
  // The recognizer's models and the trackers are the bulk of the heap: their pages go back now, or
  // glibc keeps them resident under whatever is still allocated above them.
  stages_.reset();
  release_free_memory();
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
