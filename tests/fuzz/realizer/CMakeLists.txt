# libFuzzer target for the realizer: arbitrary bytes as a BML document, parsed, planned and run.
# Seed corpus: the public BML scripts in ${DUBRAVKA_SHARED_DIR}/bml (see README.md here).
dubravka_fuzz_target(fuzz_realizer_bml SOURCES fuzz_realizer_bml.cpp DEPS dubravka_realizer)
add_subdirectory(motion)  # rig profiles and the gesture lexicon (issue 4)
