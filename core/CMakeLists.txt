# core: clock, timestamped messages, the bus, the event log and the recording format.
dubravka_module(dubravka_core
  SOURCES
    src/behaviour_messages.cpp
    src/clock.cpp
    src/diagnostic.cpp
    src/espeak_engine.cpp
    src/event_log.cpp
    src/health_messages.cpp
    src/json_checker.cpp
    src/json_locate.cpp
    src/local_bus.cpp
    src/media.cpp
    src/message_registry.cpp
    src/mosquitto.cpp
    src/origin_reorderer.cpp
    src/paths.cpp
    src/perception_messages.cpp
    src/pose.cpp
    src/session.cpp
    src/session_media.cpp
    src/session_reader.cpp
    src/speech_messages.cpp
    src/subscription_impl.cpp
    src/time.cpp
    src/topic_pattern.cpp
    src/xml_text.cpp
  PUBLIC_DEPS nlohmann_json::nlohmann_json dubravka_opencv Threads::Threads
  PRIVATE_DEPS spdlog::spdlog PkgConfig::SNDFILE)
target_compile_definitions(dubravka_core PRIVATE
  DUBRAVKA_DEFAULT_SHARED_DIR="${DUBRAVKA_SHARED_DIR}"
  DUBRAVKA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
