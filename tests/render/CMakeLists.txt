# The third-party libraries' process-lifetime allocations that LeakSanitizer is told to ignore: the same
# list as the dubravka executable's.
set(DUBRAVKA_LSAN_SUPPRESSIONS ${CMAKE_SOURCE_DIR}/app/src/lsan_suppressions.cpp)

# Render suite (issue 6): the glTF loader on good and bad files, pose evaluation, offscreen reference renders
# (compared with tests/render/data/*.png by SSIM and mean absolute difference), frame writing, the visitor
# renderer, and `dubravka render`. The window back end has its own executable, run under xvfb-run.
dubravka_test(render_tests GL_DRIVER
  SOURCES
    render_test_support.cpp
    ${DUBRAVKA_LSAN_SUPPRESSIONS}
    loader_test.cpp
    rig_test.cpp
    reference_test.cpp
    frame_writer_test.cpp
    visitor_test.cpp
    cli_test.cpp
    play_test.cpp
    speedup_test.cpp
  DEPS dubravka_render dubravka_realizer)
add_dependencies(render_tests dubravka)
target_compile_definitions(render_tests PRIVATE
  DUBRAVKA_SHARED_ASSETS="${DUBRAVKA_SHARED_DIR}/assets"
  DUBRAVKA_RENDER_OUT="${CMAKE_CURRENT_BINARY_DIR}/render_out")

# The GLFW window back end needs an X server: xvfb-run starts a private one (-a picks a free display).
find_program(XVFB_RUN xvfb-run)
add_executable(render_window_tests render_test_support.cpp ${DUBRAVKA_LSAN_SUPPRESSIONS} window_test.cpp)
target_link_libraries(render_window_tests PRIVATE dubravka_render GTest::gtest GTest::gtest_main)
target_compile_definitions(render_window_tests PRIVATE
  DUBRAVKA_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}"
  DUBRAVKA_SHARED_ASSETS="${DUBRAVKA_SHARED_DIR}/assets"
  DUBRAVKA_RENDER_OUT="${CMAKE_CURRENT_BINARY_DIR}/render_out")
dubravka_target_defaults(render_window_tests)
if(XVFB_RUN)
  add_test(NAME RenderWindow.UnderXvfb
           COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:render_window_tests>)
  set_tests_properties(RenderWindow.UnderXvfb PROPERTIES TIMEOUT 300 ENVIRONMENT "${DUBRAVKA_GL_TEST_ENV}")
else()
  message(WARNING "xvfb-run not found: the window back end test is not run")
endif()
