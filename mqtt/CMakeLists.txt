# mqtt: the bus across processes and machines, over an MQTT broker (libmosquitto).
pkg_check_modules(MOSQUITTO REQUIRED IMPORTED_TARGET libmosquitto)
dubravka_module(dubravka_mqtt
  SOURCES
    src/bus_url.cpp
    src/envelope.cpp
    src/mqtt_bus.cpp
    src/mqtt_network.cpp
    src/monitor.cpp
    src/split_messages.cpp
  PUBLIC_DEPS dubravka_core
  PRIVATE_DEPS PkgConfig::MOSQUITTO spdlog::spdlog nlohmann_json::nlohmann_json)
