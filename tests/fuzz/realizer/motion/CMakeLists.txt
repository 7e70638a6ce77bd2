# libFuzzer target for the motion data files: arbitrary bytes as a rig profile (on dubravka.glb) and as a
# gesture lexicon. Seed corpus: assets/rigs/*.json and assets/gestures/lexicon.json.
dubravka_fuzz_target(fuzz_motion_data SOURCES fuzz_motion_data.cpp DEPS dubravka_realizer)
