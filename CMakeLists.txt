cmake_minimum_required(VERSION 3.25)
project(Dubravka VERSION 0.1.0 LANGUAGES CXX)

# Dubravka: a multiparty kiosk with an embodied conversational agent.
# One library target per top-level folder; see README.md for the layout.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(DUBRAVKA_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DUBRAVKA_BUILD_BENCH "Build the Google Benchmark programs in bench/" ON)
option(DUBRAVKA_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
set(DUBRAVKA_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined or thread")
set(DUBRAVKA_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH
    "Folder with the shared assets (characters, speech); overridable at run time with DUBRAVKA_SHARED")

list(APPEND CMAKE_MODULE_PATH "${CMAKE_SOURCE_DIR}/cmake")
include(DubravkaWarnings)
include(DubravkaDependencies)

add_subdirectory(core)
add_subdirectory(perception/motion_detector)
add_subdirectory(perception/face_orientation)
add_subdirectory(asr)
add_subdirectory(dialogue/info_state)
add_subdirectory(realizer)
add_subdirectory(render)
add_subdirectory(app)

if(DUBRAVKA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DUBRAVKA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(DUBRAVKA_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
