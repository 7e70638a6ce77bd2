# render: built in issue 6. Until its sources arrive the target only carries its dependencies,
# so that app/ and tests can already link against it.
add_library(dubravka_render INTERFACE)
target_link_libraries(dubravka_render INTERFACE dubravka_core)
