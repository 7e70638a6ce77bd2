# Motion suite (issue 4): rig profiles, controllers and the pose stream on dubravka.glb and
# RobotExpressive.glb (read in place from the shared folder), the lexicon on both rigs, the CLI.
dubravka_test(realizer_motion_tests
  SOURCES
    rig_test.cpp
    face_test.cpp
    head_gaze_test.cpp
    gesture_test.cpp
    body_test.cpp
    cli_test.cpp
  DEPS dubravka_realizer)
add_dependencies(realizer_motion_tests dubravka)
