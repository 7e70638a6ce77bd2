# Realizer motion (issue 4): rig profiles, the standard skeleton and face channels, controllers (gaze, head,
# face, gestures, posture, locomotion, idle) and the mixer that turns scheduled behaviours into poses.
# GLM is header-only (libglm-dev); glTF files are read as JSON from their GLB chunk.
target_sources(dubravka_realizer PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/skeleton.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/rig.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/rig_pose.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/timeline.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/face.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gaze.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/head.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ik.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gesture.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gesture_lexicon.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/body.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/engine.cpp)
