# kiosk: the kiosk's wiring, beside app/'s commands: the input stages (perception per camera, ASR over
# the microphones), the stages after them (dialogue, realizer with speech), session checks against
# expected.json, the synthetic test session and the session builder (scenario -> rendered visitors and
# voices).
dubravka_module(dubravka_kiosk
  SOURCES
    src/kiosk.cpp
    src/kiosk_inputs.cpp
    src/session_check.cpp
    src/synthetic_session.cpp
    src/session_scenario.cpp
    src/session_builder.cpp
    src/session_builder_video.cpp
    src/session_builder_audio.cpp
    src/session_builder_truth.cpp
  PUBLIC_DEPS dubravka_core
  PRIVATE_DEPS dubravka_camera dubravka_motion_detector dubravka_face_orientation dubravka_asr dubravka_info_state
               dubravka_realizer dubravka_render spdlog::spdlog PkgConfig::SNDFILE)
