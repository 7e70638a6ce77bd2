# kiosk: the kiosk's wiring, beside app/'s commands: the input stages (perception per camera, ASR over
# the microphones), the stages after them (dialogue, realizer with speech), session checks against
# expected.json, the session timeline page, the synthetic test session, the session builder (scenario ->
# rendered visitors and voices), and the view (the pose stream drawn into a video or a window).
dubravka_module(dubravka_kiosk
  SOURCES
    src/config.cpp
    src/config_check.cpp
    src/gaze_share.cpp
    src/health.cpp
    src/kiosk.cpp
    src/kiosk_view.cpp
    src/kiosk_window.cpp
    src/pose_stream.cpp
    src/view_health.cpp
    src/view_inset.cpp
    src/view_stage.cpp
    src/kiosk_inputs.cpp
    src/script_watch.cpp
    src/recorder.cpp
    src/session_check.cpp
    src/session_check_actions.cpp
    src/behaviour_track.cpp
    src/gaze_on.cpp
    src/state_recognition.cpp
    src/synthetic_session.cpp
    src/timeline.cpp
    src/timeline_lanes.cpp
    src/timeline_html.cpp
    src/session_scenario.cpp
    src/session_builder.cpp
    src/session_builder_video.cpp
    src/session_builder_audio.cpp
    src/session_builder_truth.cpp
  PUBLIC_DEPS dubravka_core
  PRIVATE_DEPS dubravka_camera dubravka_motion_detector dubravka_face_orientation dubravka_asr dubravka_info_state
               dubravka_realizer dubravka_render spdlog::spdlog PkgConfig::SNDFILE pugixml::pugixml)
