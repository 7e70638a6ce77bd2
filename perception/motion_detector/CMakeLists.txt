# perception/motion_detector: motion and presence in the configured user areas of a camera (issue 7).
dubravka_module(dubravka_motion_detector
  SOURCES
    src/motion_detector.cpp
    src/user_areas.cpp
  PUBLIC_DEPS dubravka_core dubravka_opencv
  PRIVATE_DEPS spdlog::spdlog)
