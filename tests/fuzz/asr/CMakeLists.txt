# libFuzzer target for the JSGF and keyword-list readers; see fuzz_jsgf.cpp.
dubravka_fuzz_target(fuzz_jsgf SOURCES fuzz_jsgf.cpp DEPS dubravka_asr)
