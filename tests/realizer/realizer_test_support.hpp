#pragma once
// Helpers for the realizer suite: reading the shared BML scripts, planning them, looking up times,
// and running a realizer on a virtual clock while recording its feedback.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dubravka/core/clock.hpp"
#include "dubravka/realizer/bml_parser.hpp"
#include "dubravka/realizer/planner.hpp"
#include "dubravka/realizer/realizer.hpp"

namespace dubravka::realizer::test {

inline std::filesystem::path shared_bml() { return DUBRAVKA_SHARED_BML; }

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << "cannot read " << path;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Planned {
  ParseResult parsed;  // document-level warnings; blocks moved out into `blocks`
  std::vector<PlannedBlock> blocks;

  const PlannedBlock& block(std::size_t i = 0) const {
    if (i >= blocks.size()) throw std::runtime_error("no block " + std::to_string(i));
    return blocks[i];
  }
  // "beh:sync" in block 0 (seconds from block start); throws when it was not planned.
  double t(const std::string& ref, std::size_t block_index = 0) const {
    std::size_t colon = ref.find(':');
    const PlannedBehaviour* b = block(block_index).find(ref.substr(0, colon));
    if (!b) throw std::runtime_error(ref + ": behaviour not planned");
    const PlannedSync* s = b->find(ref.substr(colon + 1));
    if (!s) throw std::runtime_error(ref + ": no such sync point");
    return s->time;
  }
  bool planned(const std::string& behaviour, std::size_t block_index = 0) const {
    return block(block_index).find(behaviour) != nullptr;
  }
  // Every warning, document-level and per block.
  std::vector<Warning> warnings() const {
    std::vector<Warning> all = parsed.warnings;
    for (const PlannedBlock& b : blocks) all.insert(all.end(), b.warnings.begin(), b.warnings.end());
    return all;
  }
  bool has_warning(std::string_view type, std::string_view text_part = {}) const {
    for (const Warning& w : warnings())
      if (w.type == type && w.text.find(text_part) != std::string::npos) return true;
    return false;
  }
};

inline Planned plan_text(const std::string& xml, const std::string& source = "<test>") {
  static const EstimatedSpeechTiming speech;
  Planned p;
  p.parsed = parse_bml(xml, source);
  for (BlockSpec& spec : p.parsed.blocks) p.blocks.push_back(plan_block(std::move(spec), speech));
  p.parsed.blocks.clear();
  return p;
}

inline Planned plan_file(const std::string& relative) {
  std::filesystem::path path = shared_bml() / relative;
  return plan_text(read_text(path), path.string());
}

// A realizer on a virtual clock starting at 0 that records all feedback.
class Harness {
 public:
  explicit Harness(RealizerOptions options = {}) : clock_(TimePoint{}) {
    options.epoch = TimePoint{};
    realizer_ = std::make_unique<Realizer>(clock_, speech_, options);
    realizer_->add_observer([this](const Feedback& f) { feedback.push_back(f); });
  }
  Realizer& realizer() { return *realizer_; }
  VirtualClock& clock() { return clock_; }
  double now() const { return to_seconds(clock_.now() - TimePoint{}); }

  // Moves the clock event by event up to `seconds` (absolute), updating at each event.
  void run_until(double seconds) {
    TimePoint limit = TimePoint{} + from_seconds(seconds);
    while (true) {
      std::optional<TimePoint> next = realizer_->next_event_time();
      if (!next || *next > limit) break;
      if (*next > clock_.now()) clock_.set(*next);
      realizer_->update();
    }
    if (limit > clock_.now()) clock_.set(limit);
    realizer_->update();
  }
  // Event by event until nothing is waiting to happen; the clock stays at the last event. Bounded,
  // so a scheduling bug fails the test instead of hanging the suite.
  void run_to_end() {
    for (int steps = 0; steps < 1000000; ++steps) {
      std::optional<TimePoint> next = realizer_->next_event_time();
      if (!next) return;
      if (*next > clock_.now()) clock_.set(*next);
      realizer_->update();
    }
    ADD_FAILURE() << "the realizer never became idle";
  }

  std::vector<Feedback> of_kind(std::string_view kind) const {
    std::vector<Feedback> out;
    for (const Feedback& f : feedback)
      if (f.kind == kind) out.push_back(f);
    return out;
  }
  // globalTime of the feedback with this id, or -1.
  double time_of(std::string_view kind, std::string_view id) const {
    for (const Feedback& f : feedback)
      if (f.kind == kind && f.id == id) return f.global_time;
    return -1;
  }
  int count(std::string_view kind, std::string_view id) const {
    int n = 0;
    for (const Feedback& f : feedback) n += f.kind == kind && f.id == id;
    return n;
  }
  bool has_warning(std::string_view type, std::string_view text_part = {}) const {
    for (const Feedback& f : feedback)
      if (f.kind == "warningFeedback" && f.xml.find("type=\"" + std::string(type) + "\"") != std::string::npos &&
          f.xml.find(text_part) != std::string::npos)
        return true;
    return false;
  }

  std::vector<Feedback> feedback;

 private:
  VirtualClock clock_;
  EstimatedSpeechTiming speech_;
  std::unique_ptr<Realizer> realizer_;
};

}  // namespace dubravka::realizer::test
