# The information-state engine: unit tests, bad-script diagnostics, and scenario tests that run
# scripts/dubrovnik.aiml on the event files in data/ and compare with the expected transcripts.
dubravka_test(dialogue_tests
  SOURCES
    matching_test.cpp
    template_test.cpp
    states_timers_test.cpp
    interruptions_test.cpp
    dropped_lines_test.cpp
    yes_with_a_wish_test.cpp
    unheard_answer_test.cpp
    liveness_test.cpp
    bad_script_test.cpp
    bml_output_test.cpp
    grammar_test.cpp
    transcript_test.cpp
    scenario_test.cpp
    commands_test.cpp
    bus_adapter_test.cpp
    robust_matching_test.cpp
    classifier_test.cpp
    saved_state_test.cpp
    hesitation_test.cpp
  DEPS dubravka_info_state dubravka_app)
target_compile_definitions(dialogue_tests PRIVATE DUBRAVKA_SCRIPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../scripts"
  DUBRAVKA_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/../data/visitor_questions.tsv"
  DUBRAVKA_OUT_OF_SCOPE="${CMAKE_CURRENT_SOURCE_DIR}/../data/visitor_out_of_scope.tsv")
