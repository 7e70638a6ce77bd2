# Speech suite (issue 5): real espeak-ng, real pocketsphinx, real files.
dubravka_test(realizer_speech_tests
  SOURCES
    tts_test.cpp
    lipsync_test.cpp
    audio_test.cpp
    timing_test.cpp
    engine_test.cpp
    pause_test.cpp
    cli_test.cpp
  DEPS dubravka_realizer dubravka_core)
add_dependencies(realizer_speech_tests dubravka)
target_compile_definitions(realizer_speech_tests PRIVATE
  DUBRAVKA_SHARED_SPEECH="${DUBRAVKA_SHARED_DIR}/assets/speech")
