#pragma once
// The dotted message type names of the pipeline (perception/asr -> dialogue -> realizer -> render).
// Each module defines the payload struct of its own types; the names live here so that subscribers
// can use prefixes ("input.*") without knowing every producer.
#include <string_view>

namespace dubravka::types {

inline constexpr std::string_view kCameraFrame = "input.camera.frame";
inline constexpr std::string_view kAudioBlock = "input.audio.block";
inline constexpr std::string_view kSourceStatus = "input.source.status";
inline constexpr std::string_view kMotionArea = "input.motion.area";
inline constexpr std::string_view kFaceOrientation = "input.face.orientation";
inline constexpr std::string_view kUsers = "input.users";
inline constexpr std::string_view kSpeechActivity = "input.speech.activity";
inline constexpr std::string_view kSpeechRecognized = "input.speech.recognized";
inline constexpr std::string_view kSpeechUnrecognized = "input.speech.unrecognized";
inline constexpr std::string_view kSpeechCollision = "input.speech.collision";
inline constexpr std::string_view kGrammar = "dialogue.grammar";
inline constexpr std::string_view kAgentAudio = "output.audio.block";
inline constexpr std::string_view kUtterance = "dialogue.utterance";
inline constexpr std::string_view kBml = "output.bml";
inline constexpr std::string_view kRealizerFeedback = "realizer.feedback";
inline constexpr std::string_view kPose = "realizer.pose";
inline constexpr std::string_view kHealth = "kiosk.health";
inline constexpr std::string_view kFault = "kiosk.fault";

}  // namespace dubravka::types
