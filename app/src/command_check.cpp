// `dubravka check FILE`: validates a dialogue script and lists every problem with its position.
#include <iostream>

#include "dubravka/app/commands.hpp"
#include "dubravka/dialogue/script.hpp"

namespace dubravka::app {

void add_check_command(CLI::App& root, int& exit_code) {
  auto* cmd = root.add_subcommand("check", "Validate a dialogue script (AIML with Dubravka extensions)");
  auto file = std::make_shared<std::string>();
  auto strict = std::make_shared<bool>(false);
  cmd->add_option("file", *file, "The script, e.g. scripts/dubrovnik.aiml")->required();
  cmd->add_flag("--strict", *strict, "Fail on warnings too");
  cmd->callback([file, strict, &exit_code] {
    auto load = dialogue::load_script(*file);
    int errors = 0, warnings = 0;
    for (const auto& p : load.problems) {
      std::cout << p.to_string() << "\n";
      (p.severity == dialogue::Severity::Error ? errors : warnings)++;
    }
    std::cerr << *file << ": " << errors << " error(s), " << warnings << " warning(s)";
    if (load.script) std::cerr << ", " << dialogue::category_count(*load.script) << " categories";
    std::cerr << "\n";
    exit_code = (errors > 0 || (*strict && warnings > 0)) ? 1 : 0;
  });
}

}  // namespace dubravka::app
