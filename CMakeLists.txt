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

# Developers working on one module while another is half-written can stand the other in with an empty
# target: -DDUBRAVKA_STUB_MODULES="realizer;dialogue/info_state" (its tests are left out too).
set(DUBRAVKA_STUB_MODULES "" CACHE STRING "Module folders to replace by empty targets (development only)")
function(dubravka_add_module folder target)
  if(folder IN_LIST DUBRAVKA_STUB_MODULES)
    message(WARNING "module ${folder} is stubbed out (DUBRAVKA_STUB_MODULES)")
    add_library(${target} INTERFACE)
    target_link_libraries(${target} INTERFACE dubravka_core)
  else()
    add_subdirectory(${folder})
  endif()
endfunction()

set(DUBRAVKA_STUB_TESTS "")
foreach(m IN LISTS DUBRAVKA_STUB_MODULES)
  string(REGEX REPLACE "/.*" "" top "${m}")
  list(APPEND DUBRAVKA_STUB_TESTS ${top})
endforeach()

add_subdirectory(core)
dubravka_add_module(perception/camera dubravka_camera)
dubravka_add_module(perception/motion_detector dubravka_motion_detector)
dubravka_add_module(perception/face_orientation dubravka_face_orientation)
dubravka_add_module(asr dubravka_asr)
dubravka_add_module(dialogue/info_state dubravka_info_state)
dubravka_add_module(realizer dubravka_realizer)
dubravka_add_module(render dubravka_render)
add_subdirectory(mqtt)
add_subdirectory(kiosk)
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
# After every target: the sources that stay out of unity batches (cmake/DubravkaUnity.cmake).
if(CMAKE_UNITY_BUILD)
  include(DubravkaUnity)
endif()
