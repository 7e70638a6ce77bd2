# Motion benchmarks (issue 4): pose evaluation per frame with gaze, head, face, gesture and idle active,
# on both rigs, and how many characters fit in one 60 Hz frame (16.7 ms) on one core.
add_executable(bench_realizer_motion motion_bench.cpp)
target_link_libraries(bench_realizer_motion PRIVATE dubravka_realizer benchmark::benchmark)
dubravka_target_defaults(bench_realizer_motion)
