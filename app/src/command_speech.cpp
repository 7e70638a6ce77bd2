// `dubravka speech` (issue 5): placeholder until the module lands.
#include <spdlog/spdlog.h>

#include "dubravka/app/commands.hpp"

namespace dubravka::app {

void add_speech_command(CLI::App& root, int& exit_code) {
  CLI::App* cmd = root.add_subcommand("speech", "Text to speech, lip sync and the word-timing network (say, train-timing, eval-timing)");
  cmd->allow_extras();
  cmd->callback([&exit_code] {
    spdlog::error("'speech' is not built yet (issue 5)");
    exit_code = 2;
  });
}

}  // namespace dubravka::app
