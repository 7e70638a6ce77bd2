# ASR (issue 8): endpointing, attribution and collisions on synthetic mixes; recognition accuracy and
# out-of-grammar rejection on espeak-ng voices and real recordings; bad input; capture failures; CLI.
dubravka_test(asr_tests
  SOURCES
    speech_corpus.cpp
    nonspeech.cpp
    jsgf_test.cpp
    endpointer_test.cpp
    recognizer_test.cpp
    pipeline_test.cpp
    cli_test.cpp
    open_vocabulary_test.cpp
    hesitation_test.cpp
    shared_espeak_test.cpp
  DEPS dubravka_asr dubravka_kiosk dubravka_realizer)
add_dependencies(asr_tests dubravka)
