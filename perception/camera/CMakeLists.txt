# perception/camera: camera sources behind one interface (issue 7). Placeholder until its sources arrive.
add_library(dubravka_camera INTERFACE)
target_link_libraries(dubravka_camera INTERFACE dubravka_core)
