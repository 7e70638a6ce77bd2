# dialogue/info_state: built in issue 9. Until its sources arrive the target only carries its dependencies,
# so that app/ and tests can already link against it.
add_library(dubravka_info_state INTERFACE)
target_link_libraries(dubravka_info_state INTERFACE dubravka_core)
