# Perception (issue 7): bench_perception (Google Benchmark: per-stage times and two 640x480 streams
# together) and perception_eval (the measurements in perception/README.md: photos, synthetic head
# rotations, vtest.avi motion, labelled ground-truth folders).
add_executable(bench_perception perception_bench.cpp ${CMAKE_SOURCE_DIR}/tests/perception/clip.cpp)
target_include_directories(bench_perception PRIVATE ${CMAKE_SOURCE_DIR}/tests/perception)
target_link_libraries(bench_perception PRIVATE dubravka_face_orientation dubravka_camera benchmark::benchmark)
target_compile_definitions(bench_perception PRIVATE DUBRAVKA_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/perception")
dubravka_target_defaults(bench_perception)

add_executable(perception_eval perception_eval.cpp)
target_link_libraries(perception_eval PRIVATE dubravka_face_orientation dubravka_camera dubravka_opencv_faces)
dubravka_target_defaults(perception_eval)

# perception_truth: head pose against the visitor characters rendered at known yaw and pitch.
add_executable(perception_truth perception_truth.cpp ${CMAKE_SOURCE_DIR}/tests/perception/rendered_faces.cpp)
target_include_directories(perception_truth PRIVATE ${CMAKE_SOURCE_DIR}/tests/perception)
target_link_libraries(perception_truth PRIVATE dubravka_face_orientation dubravka_render)
dubravka_target_defaults(perception_truth)

# perception_clip: the rendered test clip of two visitors (tests/data/rendered_visitors/).
add_executable(perception_clip perception_clip.cpp)
target_link_libraries(perception_clip PRIVATE dubravka_render dubravka_opencv nlohmann_json::nlohmann_json)
dubravka_target_defaults(perception_clip)
