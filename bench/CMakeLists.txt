# Google Benchmark programs; numbers are reported in bench/README.md and in the issues' notes.
add_executable(bench_bus bus_bench.cpp)
target_link_libraries(bench_bus PRIVATE dubravka_core benchmark::benchmark)
dubravka_target_defaults(bench_bus)

# The bus over MQTT (issue 20): starts its own Mosquitto (the tests' broker fixture).
add_executable(bench_mqtt mqtt_bench.cpp ${CMAKE_SOURCE_DIR}/tests/mqtt/broker.cpp)
target_include_directories(bench_mqtt PRIVATE ${CMAKE_SOURCE_DIR}/tests/mqtt)
target_link_libraries(bench_mqtt PRIVATE dubravka_core dubravka_mqtt benchmark::benchmark)
dubravka_target_defaults(bench_mqtt)

add_executable(bench_session session_bench.cpp)
target_link_libraries(bench_session PRIVATE dubravka_core benchmark::benchmark)
target_compile_definitions(bench_session PRIVATE DUBRAVKA_TEST_DATA="${CMAKE_SOURCE_DIR}/tests")
dubravka_target_defaults(bench_session)

# The kiosk soak (issue 19): a plain program with --minutes, not a Google Benchmark loop.
add_executable(bench_soak soak_bench.cpp)
target_link_libraries(bench_soak PRIVATE dubravka_core dubravka_kiosk CLI11::CLI11)
target_compile_definitions(bench_soak PRIVATE DUBRAVKA_TEST_DATA="${CMAKE_SOURCE_DIR}/tests")
dubravka_target_defaults(bench_soak)

foreach(module dialogue realizer perception asr render kiosk)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt AND NOT module IN_LIST DUBRAVKA_STUB_TESTS)
    add_subdirectory(${module})
  endif()
endforeach()
# Components as processes (issue 20): a hop and the session's traffic from one process to another.
add_executable(bench_split split_bench.cpp ${CMAKE_SOURCE_DIR}/tests/mqtt/broker.cpp)
target_include_directories(bench_split PRIVATE ${CMAKE_SOURCE_DIR}/tests/mqtt)
target_link_libraries(bench_split PRIVATE dubravka_core dubravka_mqtt benchmark::benchmark)
dubravka_target_defaults(bench_split)
