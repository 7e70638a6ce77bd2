# perception/face_orientation (issue 7): face detection (OpenCV cascades, dlib HOG), 68-point
# landmarks (dlib), head pose with solvePnP and bearing correction, tracking and attention; the fusion
# of motion and faces into users; and the per-camera perception pipeline.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc objdetect calib3d)
pkg_check_modules(DLIB REQUIRED IMPORTED_TARGET dlib-1)

add_library(dubravka_opencv_faces INTERFACE IMPORTED GLOBAL)
target_link_libraries(dubravka_opencv_faces INTERFACE opencv_objdetect opencv_calib3d)
target_include_directories(dubravka_opencv_faces SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})

dubravka_module(dubravka_face_orientation
  SOURCES
    src/face_detector.cpp
    src/face_tracker.cpp
    src/ground_truth.cpp
    src/head_pose.cpp
    src/camera_fusion.cpp
    src/pipeline.cpp
    src/user_fusion.cpp
  PUBLIC_DEPS dubravka_core dubravka_motion_detector dubravka_opencv
  PRIVATE_DEPS dubravka_opencv_faces PkgConfig::DLIB blas lapack spdlog::spdlog)
# dlib's detector and shape predictor are header templates compiled here: keep them optimised in
# Debug and sanitizer builds too, or the face tests crawl.
set_source_files_properties(src/face_detector.cpp PROPERTIES COMPILE_OPTIONS "-O2")
