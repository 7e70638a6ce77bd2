// `dubravka session info|check|synth|build`: look at, validate and make recorded sessions.
#include <iostream>
#include <memory>

#include "dubravka/app/commands.hpp"
#include "dubravka/kiosk/session_builder.hpp"
#include "dubravka/kiosk/synthetic_session.hpp"

namespace dubravka::app {

using kiosk::SyntheticSessionOptions;
using kiosk::write_synthetic_session;
namespace {

int check_sessions(const std::vector<std::string>& dirs) {
  int failed = 0;
  for (const auto& dir : dirs) {
    try {
      Session s = load_session(dir);
      for (const auto& w : s.warnings) std::cout << "warning: " << w.to_string() << "\n";
      std::cout << dir << ": ok (" << s.cameras.size() << " camera(s), " << s.microphones.size() << " microphone(s), "
                << to_seconds(s.duration) << " s)\n";
    } catch (const InputError& e) {
      ++failed;
      for (const auto& d : e.diagnostics()) std::cout << "error: " << d.to_string() << "\n";
    }
  }
  return failed == 0 ? 0 : 1;
}

int print_info(const std::string& dir) {
  try {
    Session s = load_session(dir);
    auto j = session_to_json(s);
    for (std::size_t i = 0; i < s.cameras.size(); ++i) j["cameras"][i]["frame_count"] = s.cameras[i].frame_count;
    for (std::size_t i = 0; i < s.microphones.size(); ++i) j["microphones"][i]["sample_count"] = s.microphones[i].sample_count;
    if (s.expected)
      j["expected_counts"] = {{"situations", s.expected->situations.size()}, {"actions", s.expected->actions.size()}};
    std::cout << j.dump(2) << "\n";
    return 0;
  } catch (const InputError& e) {
    for (const auto& d : e.diagnostics()) std::cerr << "error: " << d.to_string() << "\n";
    return 2;
  }
}

}  // namespace

void add_session_command(CLI::App& root, int& exit_code) {
  CLI::App* cmd = root.add_subcommand("session", "Inspect, validate or generate recorded sessions");
  cmd->require_subcommand(1);

  auto dirs = std::make_shared<std::vector<std::string>>();
  CLI::App* check = cmd->add_subcommand("check", "Validate sessions: JSON, media files, expectations");
  check->add_option("dirs", *dirs, "Session folders")->required();
  check->callback([dirs, &exit_code] { exit_code = check_sessions(*dirs); });

  auto info_dir = std::make_shared<std::string>();
  CLI::App* info = cmd->add_subcommand("info", "Print a session's description with measured frame and sample counts");
  info->add_option("dir", *info_dir, "Session folder")->required();
  info->callback([info_dir, &exit_code] { exit_code = print_info(*info_dir); });

  auto synth_dir = std::make_shared<std::string>();
  auto options = std::make_shared<SyntheticSessionOptions>();
  CLI::App* synth = cmd->add_subcommand("synth", "Generate a synthetic two-visitor session with ground truth");
  synth->add_option("dir", *synth_dir, "Output folder (created)")->required();
  synth->add_option("--seconds", options->seconds, "Length")->check(CLI::Range(10.0, 600.0))->capture_default_str();
  synth->add_option("--fps", options->fps, "Camera frame rate")->check(CLI::Range(1.0, 60.0))->capture_default_str();
  synth->add_option("--seed", options->seed, "Noise seed")->capture_default_str();
  synth->callback([synth_dir, options, &exit_code] {
    Session s = write_synthetic_session(*synth_dir, *options);
    std::cout << "wrote " << s.file.string() << "\n";
    exit_code = 0;
  });

  auto scenario = std::make_shared<std::string>();
  auto build_dir = std::make_shared<std::string>();
  auto build_options = std::make_shared<kiosk::SessionBuildOptions>();
  CLI::App* build = cmd->add_subcommand("build", "Build a realistic session from a scenario: rendered visitors, voices, expected.json");
  build->add_option("scenario", *scenario, "Scenario file (docs/recording-format.md, Building a session)")->required();
  build->add_option("dir", *build_dir, "Output folder (created)")->required();
  build->add_flag("--keep-videos", build_options->keep_videos,
                  "Keep the camera videos already in DIR (after changing only lines or sounds)");
  build->callback([scenario, build_dir, build_options, &exit_code] {
    try {
      Session s = kiosk::build_session(*scenario, *build_dir, *build_options);
      std::cout << "wrote " << s.file.string() << " (" << to_seconds(s.duration) << " s, " << s.cameras.size()
                << " camera(s), " << (s.expected ? s.expected->situations.size() : 0) << " situations, "
                << (s.expected ? s.expected->actions.size() : 0) << " actions)\n";
      exit_code = 0;
    } catch (const InputError& e) {
      for (const auto& d : e.diagnostics()) std::cerr << "error: " << d.to_string() << "\n";
      exit_code = 2;
    } catch (const std::exception& e) {
      std::cerr << "dubravka session build: " << e.what() << "\n";
      exit_code = 1;
    }
  });
}

}  // namespace dubravka::app
