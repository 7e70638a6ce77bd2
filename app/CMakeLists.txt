# app: the `dubravka` executable and its subcommands. Each command lives in its own file under src/.
dubravka_module(dubravka_app
  SOURCES
    src/bus_option.cpp
    src/command_asr.cpp
    src/command_bml.cpp
    src/command_chat.cpp
    src/command_eval_dialogue.cpp
    src/command_check.cpp
    src/command_component.cpp
    src/command_monitor.cpp
    src/monitor_frame.cpp
    src/split_inputs.cpp
    src/split_link.cpp
    src/split_live.cpp
    src/split_live_run.cpp
    src/split_processes.cpp
    src/split_render.cpp
    src/split_replay.cpp
    src/split_stages.cpp
    src/command_perceive.cpp
    src/command_play.cpp
    src/play_frame_setup.cpp
    src/play_headless.cpp
    src/play_realization.cpp
    src/offline_realization.cpp
    src/play_timeline.cpp
    src/play_window.cpp
    src/command_record.cpp
    src/command_render.cpp
    src/live_devices.cpp
    src/command_replay.cpp
    src/command_run.cpp
    src/run_live.cpp
    src/command_session.cpp
    src/command_speech.cpp
    src/command_speech_eval.cpp
    src/command_speech_train.cpp
    src/command_timeline.cpp
    src/view_options.cpp
  PUBLIC_DEPS dubravka_core dubravka_kiosk CLI11::CLI11
  PRIVATE_DEPS dubravka_mqtt dubravka_camera dubravka_motion_detector dubravka_face_orientation dubravka_asr dubravka_info_state
               dubravka_realizer dubravka_render spdlog::spdlog PkgConfig::SNDFILE)

add_executable(dubravka src/main.cpp src/lsan_suppressions.cpp)
target_link_libraries(dubravka PRIVATE dubravka_app spdlog::spdlog)
dubravka_target_defaults(dubravka)
