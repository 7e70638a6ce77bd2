# Unity builds (tools/test.sh turns CMAKE_UNITY_BUILD on for CI's two full builds; the presets build file
# by file). A source that cannot share a batch with its neighbours compiles on its own: each line below
# names why. Usually two files of one target define the same helper in an anonymous namespace, or a file
# defines a class member of an anonymous-namespace type, which GCC's -Wsubobject-linkage rejects once the
# file is #included into a batch. bash tools/unity-check.sh BUILD_DIR names every collision in one run.
# SKIP_UNITY_BUILD_INCLUDE left the file in its batch with Debian 12's CMake 3.25.1 (tried); CMake does
# leave out every source with compile definitions of its own, so the file gets one that nothing reads.
function(dubravka_no_unity target)
  if(TARGET ${target})
    set_property(SOURCE ${ARGN} TARGET_DIRECTORY ${target} APPEND PROPERTY COMPILE_DEFINITIONS DUBRAVKA_OWN_UNIT)
  endif()
endfunction()

set(S ${CMAKE_SOURCE_DIR})
# pocketsphinx/sphinxbase and OpenCV both declare a global `int64`.
dubravka_no_unity(dubravka_asr ${S}/asr/src/recognizer.cpp ${S}/asr/src/recognizer_decode.cpp ${S}/asr/src/recognizer_lm.cpp
                  ${S}/asr/src/recognizer_support.cpp ${S}/asr/src/jsgf_parser.cpp ${S}/asr/src/language_model.cpp)
# Members of anonymous-namespace types (-Wsubobject-linkage).
dubravka_no_unity(dubravka_asr ${S}/asr/src/pipeline.cpp)
dubravka_no_unity(dubravka_render ${S}/render/src/overlay.cpp)
dubravka_no_unity(dubravka_kiosk ${S}/kiosk/src/kiosk_view.cpp)
# The same file-local names as a neighbour (kFormat, upper, fixed, read_file, interrupted, using-directives).
dubravka_no_unity(dubravka_info_state ${S}/dialogue/info_state/src/engine_state.cpp)
dubravka_no_unity(dubravka_realizer ${S}/realizer/src/behaviour_model.cpp)
dubravka_no_unity(dubravka_kiosk ${S}/kiosk/src/session_check_actions.cpp)
dubravka_no_unity(dubravka_app ${S}/app/src/command_bml.cpp ${S}/app/src/command_perceive.cpp ${S}/app/src/command_speech.cpp
                  ${S}/app/src/command_speech_eval.cpp ${S}/app/src/command_speech_train.cpp ${S}/app/src/split_replay.cpp)
# Tests: each file's own helpers (temp, q, kGrammar, model, kFps ...) under the names a neighbour uses,
# and bus_test.cpp's StuckSubscriber (-Wsubobject-linkage).
dubravka_no_unity(core_tests ${S}/tests/core/bus_test.cpp)
dubravka_no_unity(app_tests ${S}/tests/app/conversation_test.cpp ${S}/tests/app/replay_check_test.cpp)
dubravka_no_unity(asr_tests ${S}/tests/asr/cli_test.cpp ${S}/tests/asr/pipeline_test.cpp)
dubravka_no_unity(dialogue_tests ${S}/tests/dialogue/commands_test.cpp)
dubravka_no_unity(perception_tests ${S}/tests/perception/long_stand_test.cpp ${S}/tests/perception/pipeline_test.cpp
                  ${S}/tests/perception/two_cameras_test.cpp)
# The realizer's test files nearly all define their own kMs and bml(): that program is built file by file.
if(TARGET realizer_tests)
  set_target_properties(realizer_tests PROPERTIES UNITY_BUILD OFF)
endif()
dubravka_no_unity(realizer_speech_tests ${S}/tests/realizer/speech/cli_test.cpp)
dubravka_no_unity(render_tests ${S}/tests/render/play_test.cpp)
# On main after 5b1b7c5 (merged there): the snapshot and live-split tests' kSession is a path, not a string.
dubravka_no_unity(mqtt_tests ${S}/tests/mqtt/mqtt_snapshot_test.cpp)
dubravka_no_unity(mqtt_render_tests ${S}/tests/mqtt/mqtt_live_split_test.cpp)
unset(S)
