# libFuzzer target for the user-area parser (`dubravka perceive --areas`, configuration strings).
dubravka_fuzz_target(fuzz_user_areas SOURCES fuzz_user_areas.cpp DEPS dubravka_motion_detector)
