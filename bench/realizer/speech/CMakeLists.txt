# Speech benchmarks (issue 5): time to first audio for a 25-word sentence, network inference per word.
add_executable(bench_speech speech_bench.cpp)
target_link_libraries(bench_speech PRIVATE dubravka_realizer benchmark::benchmark)
dubravka_target_defaults(bench_speech)
