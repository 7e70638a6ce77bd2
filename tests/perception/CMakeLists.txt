# Perception (issue 7): camera sources and the runner, user areas, motion, faces and head pose,
# fusion, the pipeline on recorded sessions and generated clips, and `dubravka perceive`.
dubravka_test(perception_tests GL_DRIVER  # the rendered-visitor tests
  SOURCES
    clip.cpp
    camera_test.cpp
    user_areas_test.cpp
    motion_test.cpp
    face_test.cpp
    fusion_test.cpp
    pipeline_test.cpp
    rendered_faces.cpp
    rendered_pose_test.cpp
    long_stand_test.cpp
    camera_fusion_test.cpp
    two_cameras_test.cpp
  DEPS dubravka_face_orientation dubravka_camera dubravka_motion_detector dubravka_render dubravka_kiosk)
add_dependencies(perception_tests dubravka)
