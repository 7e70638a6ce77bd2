# Dialogue engine benchmarks: script load time (dubrovnik.aiml, target < 50 ms; a generated
# 10,000-category script, target < 500 ms) and event-to-BML latency (target < 1 ms).
add_executable(bench_dialogue bench_dialogue.cpp)
target_link_libraries(bench_dialogue PRIVATE dubravka_info_state benchmark::benchmark)
target_compile_definitions(bench_dialogue PRIVATE DUBRAVKA_SCRIPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../scripts")
dubravka_target_defaults(bench_dialogue)
