# asr: built in issue 8. Until its sources arrive the target only carries its dependencies,
# so that app/ and tests can already link against it.
add_library(dubravka_asr INTERFACE)
target_link_libraries(dubravka_asr INTERFACE dubravka_core)
