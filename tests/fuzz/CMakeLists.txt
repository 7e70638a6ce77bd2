# libFuzzer targets (clang only): cmake --preset fuzz && cmake --build --preset fuzz, then see
# tests/fuzz/README.md for the run commands.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "DUBRAVKA_BUILD_FUZZ needs clang (use the 'fuzz' preset)")
endif()

function(dubravka_fuzz_target name)
  cmake_parse_arguments(F "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_link_libraries(${name} PRIVATE ${F_DEPS})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  dubravka_target_defaults(${name})
endfunction()

dubravka_fuzz_target(fuzz_session_json SOURCES fuzz_session_json.cpp DEPS dubravka_core)
dubravka_fuzz_target(fuzz_event_log SOURCES fuzz_event_log.cpp DEPS dubravka_core)
# The kiosk configuration parser needs only core: its source is built in, not the whole kiosk library.
dubravka_fuzz_target(fuzz_kiosk_config SOURCES fuzz_kiosk_config.cpp ${CMAKE_SOURCE_DIR}/kiosk/src/config.cpp DEPS dubravka_core)
target_include_directories(fuzz_kiosk_config PRIVATE ${CMAKE_SOURCE_DIR}/kiosk/include)

foreach(module dialogue realizer perception asr render)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt AND NOT module IN_LIST DUBRAVKA_STUB_TESTS)
    add_subdirectory(${module})
  endif()
endforeach()
