# perception/motion_detector: built in issue 7. Until its sources arrive the target only carries its dependencies,
# so that app/ and tests can already link against it.
add_library(dubravka_motion_detector INTERFACE)
target_link_libraries(dubravka_motion_detector INTERFACE dubravka_core)
