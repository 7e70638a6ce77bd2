# perception/camera: camera sources behind one interface (issue 7): V4L2 through libv4l2, libcamera,
# OpenCV VideoCapture (files, device indexes, URLs) and the recorded-session reader; the CameraRunner
# publishes their frames on the bus and reports a camera that fails, stalls or turns black.
pkg_check_modules(V4L2 REQUIRED IMPORTED_TARGET libv4l2)
pkg_check_modules(LIBCAMERA REQUIRED IMPORTED_TARGET libcamera)

dubravka_module(dubravka_camera
  SOURCES
    src/camera_runner.cpp
    src/frame_source.cpp
    src/libcamera_source.cpp
    src/session_source.cpp
    src/snapshot.cpp
    src/v4l2_source.cpp
    src/video_capture_source.cpp
  PUBLIC_DEPS dubravka_core dubravka_opencv
  PRIVATE_DEPS spdlog::spdlog PkgConfig::V4L2 PkgConfig::LIBCAMERA)
