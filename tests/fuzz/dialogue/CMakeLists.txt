# libFuzzer target for the dialogue script parser and engine; see fuzz_script_parser.cpp.
dubravka_fuzz_target(fuzz_script_parser SOURCES fuzz_script_parser.cpp DEPS dubravka_info_state)
