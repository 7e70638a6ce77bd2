# ASR benchmarks: real-time factor of whole-utterance decoding with both channels decoding at once
# (target < 0.1 each), endpointing cost; asr_eval prints the accuracy figures of asr/README.md.
add_library(dubravka_asr_speech_corpus STATIC ${CMAKE_SOURCE_DIR}/tests/asr/speech_corpus.cpp ${CMAKE_SOURCE_DIR}/tests/asr/nonspeech.cpp)
target_link_libraries(dubravka_asr_speech_corpus PUBLIC dubravka_asr)
target_compile_definitions(dubravka_asr_speech_corpus PRIVATE DUBRAVKA_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/asr")
dubravka_target_defaults(dubravka_asr_speech_corpus)

add_executable(asr_eval asr_eval.cpp)
target_link_libraries(asr_eval PRIVATE dubravka_asr_speech_corpus)
dubravka_target_defaults(asr_eval)

add_executable(bench_asr bench_asr.cpp)
target_link_libraries(bench_asr PRIVATE dubravka_asr_speech_corpus dubravka_kiosk benchmark::benchmark)
target_compile_definitions(bench_asr PRIVATE DUBRAVKA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
dubravka_target_defaults(bench_asr)

add_executable(asr_open_eval asr_open_eval.cpp)
target_link_libraries(asr_open_eval PRIVATE dubravka_asr_speech_corpus dubravka_kiosk)
target_compile_definitions(asr_open_eval PRIVATE DUBRAVKA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
dubravka_target_defaults(asr_open_eval)
