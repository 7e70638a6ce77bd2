// dubravka: the kiosk and its tools, one executable with subcommands.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "dubravka/app/commands.hpp"

int main(int argc, char** argv) {
  // Standard output carries results (JSON lines, tables); diagnostics go to standard error.
  spdlog::set_default_logger(spdlog::stderr_color_mt("dubravka"));
  CLI::App root{"Dubravka: a 3D talking tour guide of Dubrovnik for up to two visitors at once"};
  root.require_subcommand(1);
  root.set_version_flag("--version", "dubravka 0.1.0");
  std::string log_level = "warn";
  root.add_option("--log-level", log_level, "trace, debug, info, warn, error or off")->capture_default_str();
  root.parse_complete_callback([&] { spdlog::set_level(spdlog::level::from_str(log_level)); });

  int exit_code = 0;
  dubravka::app::add_asr_command(root, exit_code);
  dubravka::app::add_bml_command(root, exit_code);
  dubravka::app::add_chat_command(root, exit_code);
  dubravka::app::add_eval_dialogue_command(root, exit_code);
  dubravka::app::add_check_command(root, exit_code);
  dubravka::app::add_component_command(root, exit_code);
  dubravka::app::add_monitor_command(root, exit_code);
  dubravka::app::add_perceive_command(root, exit_code);
  dubravka::app::add_play_command(root, exit_code);
  dubravka::app::add_render_command(root, exit_code);
  dubravka::app::add_replay_command(root, exit_code);
  dubravka::app::add_run_command(root, exit_code);
  dubravka::app::add_record_command(root, exit_code);
  dubravka::app::add_session_command(root, exit_code);
  dubravka::app::add_speech_command(root, exit_code);
  dubravka::app::add_timeline_command(root, exit_code);

  try {
    root.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return root.exit(e);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return exit_code;
}
