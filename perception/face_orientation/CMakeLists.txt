# perception/face_orientation: built in issue 7. Until its sources arrive the target only carries its dependencies,
# so that app/ and tests can already link against it.
add_library(dubravka_face_orientation INTERFACE)
target_link_libraries(dubravka_face_orientation INTERFACE dubravka_core)
