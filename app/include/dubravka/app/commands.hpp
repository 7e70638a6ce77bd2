#pragma once
// Registration of the `dubravka` subcommands. Each adds itself to the root CLI11 app and writes the
// process exit status into `exit_code` when it runs.
#include <CLI/CLI.hpp>

namespace dubravka::app {

void add_asr_command(CLI::App& root, int& exit_code);
void add_bml_command(CLI::App& root, int& exit_code);
void add_chat_command(CLI::App& root, int& exit_code);
void add_check_command(CLI::App& root, int& exit_code);
void add_component_command(CLI::App& root, int& exit_code);
void add_monitor_command(CLI::App& root, int& exit_code);
void add_eval_dialogue_command(CLI::App& root, int& exit_code);
void add_perceive_command(CLI::App& root, int& exit_code);
void add_play_command(CLI::App& root, int& exit_code);
void add_record_command(CLI::App& root, int& exit_code);
void add_render_command(CLI::App& root, int& exit_code);
void add_replay_command(CLI::App& root, int& exit_code);
void add_run_command(CLI::App& root, int& exit_code);
void add_session_command(CLI::App& root, int& exit_code);
void add_speech_command(CLI::App& root, int& exit_code);
void add_timeline_command(CLI::App& root, int& exit_code);

}  // namespace dubravka::app
