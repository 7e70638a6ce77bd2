// `dubravka perceive` (issue 7): placeholder until the module lands.
#include <spdlog/spdlog.h>

#include "dubravka/app/commands.hpp"

namespace dubravka::app {

void add_perceive_command(CLI::App& root, int& exit_code) {
  CLI::App* cmd = root.add_subcommand("perceive", "Detect visitors, faces and attention in a video and print bus messages as JSON lines");
  cmd->allow_extras();
  cmd->callback([&exit_code] {
    spdlog::error("'perceive' is not built yet (issue 7)");
    exit_code = 2;
  });
}

}  // namespace dubravka::app
