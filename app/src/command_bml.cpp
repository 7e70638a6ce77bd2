// `dubravka bml realize FILE[@SECONDS]...`: runs BML files through the realizer on a virtual clock and
// prints every feedback element, one per line. `dubravka bml plan FILE`: the resolved timeline.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "dubravka/app/commands.hpp"
#include "dubravka/core/clock.hpp"
#include "dubravka/realizer/bml_parser.hpp"
#include "dubravka/realizer/planner.hpp"
#include "dubravka/realizer/realizer.hpp"
#include "dubravka/realizer/sync_ref.hpp"

namespace dubravka::app {
namespace {

using namespace dubravka::realizer;

struct TimedFile {
  std::string path;
  double at = 0;  // seconds on the virtual clock
  std::string text;
};

// "file.xml@2.5" -> ("file.xml", 2.5); a suffix that is not a number is part of the name.
TimedFile split_time(const std::string& arg) {
  TimedFile f{arg, 0, {}};
  std::size_t at = arg.rfind('@');
  if (at != std::string::npos) {
    if (auto seconds = parse_number(std::string_view(arg).substr(at + 1)); seconds && *seconds >= 0) {
      f.path = arg.substr(0, at);
      f.at = *seconds;
    }
  }
  return f;
}

bool read_file(const std::string& path, std::string& text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  text = s.str();
  return !in.bad();
}

int run_realize(const std::vector<std::string>& args) {
  int status = 0;
  std::vector<TimedFile> files;
  for (const std::string& arg : args) {
    TimedFile f = split_time(arg);
    if (!read_file(f.path, f.text)) {
      std::cerr << "dubravka bml realize: cannot read " << f.path << "\n";
      status = 1;
      continue;
    }
    files.push_back(std::move(f));
  }
  std::stable_sort(files.begin(), files.end(), [](const TimedFile& a, const TimedFile& b) { return a.at < b.at; });

  VirtualClock clock{TimePoint{}};
  EstimatedSpeechTiming speech;
  RealizerOptions options;
  options.epoch = TimePoint{};
  Realizer realizer(clock, speech, options);
  realizer.add_observer([](const Feedback& f) { std::cout << f.xml << "\n"; });

  std::size_t next_file = 0;
  while (true) {
    std::optional<TimePoint> next = realizer.next_event_time();
    if (next_file < files.size()) {
      TimePoint file_time = TimePoint{} + from_seconds(files[next_file].at);
      if (!next || file_time <= *next) next = file_time;
    }
    if (!next) break;
    if (*next > clock.now()) clock.set(*next);
    while (next_file < files.size() && TimePoint{} + from_seconds(files[next_file].at) <= clock.now()) {
      realizer.submit(files[next_file].text, BmlPriority::Normal, files[next_file].path);
      ++next_file;
    }
    realizer.update();
  }
  std::cout.flush();
  return status;
}

int run_plan(const std::string& path) {
  std::string text;
  if (!read_file(path, text)) {
    std::cerr << "dubravka bml plan: cannot read " << path << "\n";
    return 1;
  }
  EstimatedSpeechTiming speech;
  ParseResult parsed = parse_bml(text, path);
  for (const Warning& w : parsed.warnings) std::cout << "warning " << w.type << " " << w.id << ": " << w.text << "\n";
  char line[512];
  for (BlockSpec& spec : parsed.blocks) {
    PlannedBlock plan = plan_block(std::move(spec), speech);
    std::snprintf(line, sizeof line, "%-12s %-20s %-18s %9s %9s  %s\n", "block", "behaviour", "type", "start", "end", "sync points");
    std::cout << line;
    for (const PlannedBehaviour& b : plan.behaviours) {
      std::string syncs;
      for (const PlannedSync& s : b.syncs)
        if (s.reported) syncs += (syncs.empty() ? "" : " ") + s.name + "=" + format_seconds(s.time);
      std::snprintf(line, sizeof line, "%-12s %-20s %-18s %9s %9s  ", plan.id().c_str(), b.id().c_str(),
                    std::string(type_name(b.type())).c_str(), format_seconds(b.start()).c_str(), format_seconds(b.end()).c_str());
      std::cout << line << syncs << "\n";
    }
    for (const Warning& w : plan.warnings) std::cout << "warning " << w.type << " " << w.id << ": " << w.text << "\n";
    if (plan.failed) std::cout << "block " << plan.id() << " FAILED: " << plan.failure << "\n";
  }
  return 0;
}

}  // namespace

void add_bml_command(CLI::App& root, int& exit_code) {
  CLI::App* bml = root.add_subcommand("bml", "Realize or plan BML 1.0 / RealActor scripts");
  bml->require_subcommand(1);

  auto realize_files = std::make_shared<std::vector<std::string>>();
  CLI::App* realize = bml->add_subcommand("realize", "Run BML files on a virtual clock and print every feedback element, one per line");
  realize->add_option("files", *realize_files, "FILE[@SECONDS]: send FILE's blocks at SECONDS (default 0)")->required();
  realize->callback([realize_files, &exit_code] { exit_code = run_realize(*realize_files); });

  auto plan_file = std::make_shared<std::string>();
  CLI::App* plan = bml->add_subcommand("plan", "Print the resolved timeline of a BML file as a table");
  plan->add_option("file", *plan_file, "BML file")->required();
  plan->callback([plan_file, &exit_code] { exit_code = run_plan(*plan_file); });
}

}  // namespace dubravka::app
