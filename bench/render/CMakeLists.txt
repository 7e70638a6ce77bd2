# Render benchmarks (issue 6): glb load time, offscreen frames per second at 1280x720 with dubravka.glb fully
# animated (all 65 morphs and the skeleton change every frame), CPU time per frame outside the driver, and the
# same in a GLFW window (bench_render_window, run under xvfb-run). Figures in bench/README.md.
add_executable(bench_render render_bench.cpp)
target_link_libraries(bench_render PRIVATE dubravka_render benchmark::benchmark)
target_compile_definitions(bench_render PRIVATE DUBRAVKA_SHARED_ASSETS="${DUBRAVKA_SHARED_DIR}/assets")
dubravka_target_defaults(bench_render)

add_executable(bench_render_window render_bench.cpp)
target_link_libraries(bench_render_window PRIVATE dubravka_render benchmark::benchmark)
target_compile_definitions(bench_render_window PRIVATE DUBRAVKA_SHARED_ASSETS="${DUBRAVKA_SHARED_DIR}/assets"
                                                       DUBRAVKA_BENCH_WINDOW=1)
dubravka_target_defaults(bench_render_window)
