# libFuzzer target for the glTF loader: arbitrary bytes as a .glb (decoded images included).
# Seeds: the shared characters (../shared/assets/characters/**/*.glb) and their truncations.
dubravka_fuzz_target(fuzz_render_glb SOURCES fuzz_render_glb.cpp DEPS dubravka_render)
