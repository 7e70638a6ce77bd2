# Realizer benchmarks (issue 3): planning latency for 5/20/100 cross-referenced behaviours, and the
# scheduler's cost per frame with 10 active blocks.
add_executable(bench_realizer realizer_bench.cpp)
target_link_libraries(bench_realizer PRIVATE dubravka_realizer benchmark::benchmark)
dubravka_target_defaults(bench_realizer)

# The speech (issue 5) and motion (issue 4) parts have their own suites in subfolders.
foreach(part speech motion)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
