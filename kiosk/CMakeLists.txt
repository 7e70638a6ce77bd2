# kiosk: the kiosk's wiring, beside app/'s commands: the input stages (perception per camera, ASR over
# the microphones), the stages after them (dialogue, realizer with speech), session checks against
# expected.json, and the synthetic test session.
dubravka_module(dubravka_kiosk
  SOURCES
    src/kiosk.cpp
    src/kiosk_inputs.cpp
    src/session_check.cpp
    src/state_recognition.cpp
    src/synthetic_session.cpp
  PUBLIC_DEPS dubravka_core
  PRIVATE_DEPS dubravka_camera dubravka_motion_detector dubravka_face_orientation dubravka_asr dubravka_info_state
               dubravka_realizer spdlog::spdlog PkgConfig::SNDFILE)
