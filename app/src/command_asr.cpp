// `dubravka asr` (issue 8): placeholder until the module lands.
#include <spdlog/spdlog.h>

#include "dubravka/app/commands.hpp"

namespace dubravka::app {

void add_asr_command(CLI::App& root, int& exit_code) {
  CLI::App* cmd = root.add_subcommand("asr", "Recognize speech in WAV files (two localized microphones) and print bus messages as JSON lines");
  cmd->allow_extras();
  cmd->callback([&exit_code] {
    spdlog::error("'asr' is not built yet (issue 8)");
    exit_code = 2;
  });
}

}  // namespace dubravka::app
