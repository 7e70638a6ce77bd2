# Project-wide compile settings applied to every Dubravka target (never to third-party code).

# gold links the many test programs (large static libraries, debug info) several times faster than bfd.
option(DUBRAVKA_GOLD "Link with GNU gold when it is installed" ON)
if(DUBRAVKA_GOLD AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  find_program(DUBRAVKA_LD_GOLD ld.gold)
  if(DUBRAVKA_LD_GOLD)
    add_link_options(-fuse-ld=gold)
  endif()
endif()

if(DUBRAVKA_SANITIZE)
  string(REPLACE "," ";" _dubravka_sanitizers "${DUBRAVKA_SANITIZE}")
  foreach(_s IN LISTS _dubravka_sanitizers)
    add_compile_options(-fsanitize=${_s})
    add_link_options(-fsanitize=${_s})
  endforeach()
  # Stop at the first UB report instead of printing and carrying on: a test must fail on it.
  if("undefined" IN_LIST _dubravka_sanitizers)
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
  add_compile_options(-fno-omit-frame-pointer)
endif()

# Precompiled headers: the standard library and nlohmann-json (and GoogleTest in the tests) parsed once
# per target instead of once per file (about 16 % less compile CPU). Off by default: with them GCC 12's
# -O2 inlining changes and it reports false -Warray-bounds on `string + literal + string` in several files.
option(DUBRAVKA_PCH "Precompile the common headers of each target" OFF)
set(DUBRAVKA_PCH_HEADERS <algorithm> <chrono> <cstdint> <filesystem> <functional> <map> <memory> <mutex>
    <optional> <sstream> <string> <string_view> <unordered_map> <utility> <variant> <vector> <nlohmann/json.hpp>)

function(dubravka_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
  target_compile_features(${target} PUBLIC cxx_std_20)
  if(DUBRAVKA_PCH)
    target_precompile_headers(${target} PRIVATE ${DUBRAVKA_PCH_HEADERS} ${ARGN})
  endif()
endfunction()

# dubravka_module(<target> [SOURCES ...] [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# A library for one top-level folder with its public headers under include/.
function(dubravka_module target)
  cmake_parse_arguments(M "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${target} STATIC ${M_SOURCES})
  target_include_directories(${target} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(${target} PUBLIC ${M_PUBLIC_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  dubravka_target_defaults(${target})
endfunction()
