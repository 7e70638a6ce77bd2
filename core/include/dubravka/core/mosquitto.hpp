#pragma once
// A mosquitto broker started on loopback for this process's own use (`replay --split` without a
// broker, the MQTT tests' fixture): the free port, and the start that waits until it listens.
#include <sys/types.h>

#include <filesystem>

namespace dubravka::core {

// A TCP port on 127.0.0.1 that was free a moment ago (bound to port 0 and released); 0 when none.
int free_loopback_port();

// Starts `mosquitto -c conf` with its output appended to `log` and waits up to 5 s until it accepts
// connections on 127.0.0.1:`port`; returns its pid. Throws std::runtime_error with mosquitto's log
// when it exits at start or does not listen.
pid_t start_mosquitto(const std::filesystem::path& conf, const std::filesystem::path& log, int port);

}  // namespace dubravka::core
