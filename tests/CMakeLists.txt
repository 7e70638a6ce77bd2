# GoogleTest suites, one executable per module, discovered by ctest.
include(GoogleTest)

# GL_DRIVER: the tests load Mesa's GL driver, which is dlopen'ed and unloaded at exit, so LeakSanitizer
# cannot name (or be told to ignore) the allocations it keeps; leak checking is off for those tests only
# (ASan and UBSan still check every access).
set(DUBRAVKA_GL_TEST_ENV "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
# TIMEOUT: seconds per test (default 120); the recorded sessions' real-pipeline replays take longer on a
# loaded 2-core machine, which is no fault of theirs.
function(dubravka_test name)
  cmake_parse_arguments(T "GL_DRIVER;SERIAL" "TIMEOUT" "SOURCES;DEPS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  set(serial FALSE)
  if(T_SERIAL)
    set(serial TRUE)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    DUBRAVKA_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}"
    DUBRAVKA_DUBRAVKA_EXE="$<TARGET_FILE:dubravka>")
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
  dubravka_target_defaults(${name} <gtest/gtest.h>)
  if(T_GL_DRIVER)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${T_TIMEOUT} RUN_SERIAL ${serial} ENVIRONMENT "${DUBRAVKA_GL_TEST_ENV}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${T_TIMEOUT} RUN_SERIAL ${serial})
  endif()
endfunction()

# ThreadSanitizer run (the tsan preset): the concurrent core on its own, so that build needs only
# dubravka_core (core_tests also links the app for its session generator).
if(DUBRAVKA_SANITIZE MATCHES "thread")
  add_executable(core_concurrency_tests core/clock_test.cpp core/bus_test.cpp core/bus_stress_test.cpp
                 core/origin_reorderer_test.cpp core/event_log_test.cpp)
  target_link_libraries(core_concurrency_tests PRIVATE dubravka_core GTest::gtest GTest::gtest_main)
  target_compile_definitions(core_concurrency_tests PRIVATE DUBRAVKA_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}")
  dubravka_target_defaults(core_concurrency_tests)
  gtest_discover_tests(core_concurrency_tests TEST_PREFIX "tsan." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  # The MQTT bus's threads (network loop, sender, local delivery) against a real broker.
  add_executable(mqtt_concurrency_tests mqtt/broker.cpp mqtt/mqtt_bus_test.cpp mqtt/mqtt_faults_test.cpp)
  target_link_libraries(mqtt_concurrency_tests PRIVATE dubravka_core dubravka_mqtt GTest::gtest GTest::gtest_main)
  target_compile_definitions(mqtt_concurrency_tests PRIVATE DUBRAVKA_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}")
  dubravka_target_defaults(mqtt_concurrency_tests)
  gtest_discover_tests(mqtt_concurrency_tests TEST_PREFIX "tsan." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endif()

dubravka_test(core_tests
  SOURCES
    core/clock_test.cpp
    core/time_test.cpp
    core/bus_test.cpp
    core/bus_stress_test.cpp
    core/origin_reorderer_test.cpp
    core/event_log_test.cpp
    core/session_test.cpp
    core/session_reader_test.cpp
  DEPS dubravka_core dubravka_app)

dubravka_test(app_tests
  SOURCES app/cli_test.cpp app/kiosk_test.cpp app/replay_check_test.cpp app/conversation_test.cpp app/view_test.cpp
  DEPS dubravka_core dubravka_app dubravka_info_state)
add_dependencies(app_tests dubravka)

# Every recorded session replayed through the real pipeline: the tour takes minutes of wall time under load.
dubravka_test(session_tests
  SOURCES app/session_builder_test.cpp
  DEPS dubravka_core dubravka_app
  TIMEOUT 300)
add_dependencies(session_tests dubravka)

# The kiosk's session checks and timeline page (the browser test runs headless Chromium; skipped without it).
dubravka_test(kiosk_timeline_tests
  SOURCES kiosk/session_check_test.cpp kiosk/timeline_test.cpp kiosk/timeline_browser_test.cpp kiosk/script_flow_test.cpp
  DEPS dubravka_core dubravka_kiosk dubravka_opencv)
add_dependencies(kiosk_timeline_tests dubravka)

# Running a kiosk for months (issue 19): file-backed devices, configuration, health, recording,
# script reloading, faults.
dubravka_test(ops_tests
  SOURCES ops/ops_support.cpp ops/live_files_test.cpp ops/run_live_test.cpp ops/config_test.cpp ops/health_test.cpp ops/record_test.cpp ops/script_reload_test.cpp ops/faults_test.cpp ops/monitor_test.cpp ops/memory_release_test.cpp
  DEPS dubravka_core dubravka_camera dubravka_asr dubravka_kiosk dubravka_render dubravka_opencv PkgConfig::SNDFILE spdlog::spdlog)
add_dependencies(ops_tests dubravka)
# The health overlay is drawn in this process, through Mesa's GL driver (see GL_DRIVER above).
dubravka_test(ops_gl_tests GL_DRIVER
  SOURCES ops/ops_support.cpp ops/health_overlay_test.cpp
  DEPS dubravka_core dubravka_camera dubravka_asr dubravka_kiosk dubravka_render dubravka_opencv PkgConfig::SNDFILE)
add_dependencies(ops_gl_tests dubravka)

# Each module's own suite lives in tests/<module>/ with its own CMakeLists.txt (using dubravka_test).
foreach(module dialogue realizer perception asr render)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt AND NOT module IN_LIST DUBRAVKA_STUB_TESTS)
    add_subdirectory(${module})
  endif()
endforeach()

# The bus over MQTT (issue 20): each test starts its own Mosquitto on 127.0.0.1 on a free port.
# SERIAL: beside another test under ctest -j2, the bundled replay over the broker has lost its last
# message to the far clients (2 of 4 CI runs on 24 December; never alone): not found yet.
# Kept after the shutdown fix (be17793): 3 repeats beside two other test programs at load 11-15 all failed,
# on the far logger's 110 s budget (--seconds 110) rather than a lost last message: not shown safe yet.
dubravka_test(mqtt_tests SERIAL
  SOURCES mqtt/broker.cpp mqtt/mqtt_bus_test.cpp mqtt/mqtt_faults_test.cpp mqtt/mqtt_replay_test.cpp mqtt/mqtt_monitor_test.cpp
          mqtt/mqtt_snapshot_test.cpp
  DEPS dubravka_core dubravka_mqtt dubravka_kiosk dubravka_camera)
add_dependencies(mqtt_tests dubravka)
# The sanitizer pass runs none of the split-process tests (the sanitize test preset leaves out MqttSplit.* and
# MqttRender.*): their programs are not built there.
if(NOT DUBRAVKA_SANITIZE)
# The components as processes: each test replays a session twice (one process, then split), minutes on a loaded machine.
dubravka_test(mqtt_split_tests
  SOURCES mqtt/broker.cpp mqtt/mqtt_split_test.cpp
  DEPS dubravka_core dubravka_mqtt nlohmann_json::nlohmann_json
  TIMEOUT 300)
add_dependencies(mqtt_split_tests dubravka)
# The render component (GL offscreen in its own process; see GL_DRIVER above): each test replays a session split.
dubravka_test(mqtt_render_tests GL_DRIVER
  SOURCES mqtt/broker.cpp mqtt/mqtt_render_test.cpp mqtt/mqtt_live_split_test.cpp
  DEPS dubravka_core dubravka_mqtt PkgConfig::SNDFILE
  TIMEOUT 300)
add_dependencies(mqtt_render_tests dubravka)
endif()
