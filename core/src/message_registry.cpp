#include "dubravka/core/message_registry.hpp"

#include "dubravka/core/behaviour_messages.hpp"
#include "dubravka/core/health_messages.hpp"
#include "dubravka/core/media.hpp"
#include "dubravka/core/perception_messages.hpp"
#include "dubravka/core/pose.hpp"
#include "dubravka/core/speech_messages.hpp"

namespace dubravka {

std::shared_ptr<const Payload> MessageRegistry::decode(const std::string& type, const nlohmann::json& payload) const {
  auto it = decoders_.find(type);
  if (it == decoders_.end()) return std::make_shared<JsonPayload>(payload);
  return it->second(payload);
}

MessageRegistry MessageRegistry::with_core_types() {
  MessageRegistry registry;
  registry.add<VideoFrame>();
  registry.add<AudioBlock>();
  registry.add<SourceStatus>();
  registry.add<CameraSnapshotRequest>();
  registry.add<CameraSnapshot>();
  registry.add<BmlRequest>();
  registry.add<Utterance>();
  registry.add<RealizerFeedback>();
  registry.add<MotionArea>();
  registry.add<FaceOrientation>();
  registry.add<Users>();
  registry.add<SpeechActivity>();
  registry.add<SpeechRecognized>();
  registry.add<SpeechUnrecognized>();
  registry.add<SpeechCollision>();
  registry.add<SpeechIgnored>();
  registry.add<RecognitionGrammar>();
  registry.add<AgentAudio>();
  registry.add<CharacterPose>();
  registry.add<Health>();
  registry.add<Fault>();
  return registry;
}

}  // namespace dubravka
