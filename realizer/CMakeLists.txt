# realizer: built in issue 3, 4 and 5. Until its sources arrive the target only carries its dependencies,
# so that app/ and tests can already link against it.
add_library(dubravka_realizer INTERFACE)
target_link_libraries(dubravka_realizer INTERFACE dubravka_core)
