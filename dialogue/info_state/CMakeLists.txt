# dialogue/info_state: the information-state script engine (AIML 1.0.1 plus Dubravka extensions).
dubravka_module(dubravka_info_state
  SOURCES
    src/bml_builder.cpp
    src/classifier.cpp
    src/builtin_variables.cpp
    src/bus_adapter.cpp
    src/bus_adapter_barge_in.cpp
    src/bus_adapter_side_talk.cpp
    src/bus_adapter_state.cpp
    src/condition.cpp
    src/engine.cpp
    src/engine_feedback.cpp
    src/engine_attention.cpp
    src/engine_choice.cpp
    src/engine_state.cpp
    src/engine_template.cpp
    src/evaluation.cpp
    src/example_checks.cpp
    src/grammar.cpp
    src/graphmaster.cpp
    src/hesitation.cpp
    src/input_event.cpp
    src/line_index.cpp
    src/pattern.cpp
    src/retrieval.cpp
    src/script_checks.cpp
    src/text_util.cpp
    src/script_parser.cpp
    src/template_parser.cpp
    src/transcript.cpp
    src/understanding_parser.cpp
  PUBLIC_DEPS dubravka_core
  PRIVATE_DEPS pugixml::pugixml spdlog::spdlog dubravka_stemmer)
