// `dubravka render` (issue 6): placeholder until the module lands.
#include <spdlog/spdlog.h>

#include "dubravka/app/commands.hpp"

namespace dubravka::app {

void add_render_command(CLI::App& root, int& exit_code) {
  CLI::App* cmd = root.add_subcommand("render", "Render glTF characters offscreen or in a window (poses from JSON lines)");
  cmd->allow_extras();
  cmd->callback([&exit_code] {
    spdlog::error("'render' is not built yet (issue 6)");
    exit_code = 2;
  });
}

}  // namespace dubravka::app
