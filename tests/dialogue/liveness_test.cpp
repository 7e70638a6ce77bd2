// The tour never stalls. Random visits (arrivals, answers, questions, noise, collisions, looks away,
// departures) on the kiosk's timers, then the visitors stand quietly facing her: while someone is there
// and the tour is not over, she speaks again within 40 s of her last line's end. A stall found this way:
// a collision in FirstTime followed by silence left the first stop waiting for a turn for ever.
#include <cstdlib>
#include <deque>
#include <random>

#include "dubravka/dialogue/transcript.hpp"
#include "test_support.hpp"

namespace dubravka::dialogue::testing {
namespace {

constexpr double kStep = 0.1;       // s
constexpr double kLongestSilence = 40;  // s: the longest timer chain is the first question's 20 + 8 s
#if defined(__SANITIZE_ADDRESS__)
constexpr std::uint32_t kVisits = 3;  // 9 s for 30 optimized, over 120 s under AddressSanitizer
#else
constexpr std::uint32_t kVisits = 30;
#endif

class Kiosk {
 public:
  Kiosk() : h_(tour_script(), kiosk_options()) {}

  // The lines she says: one after the other, a REPLACE cuts all, a MERGE goes alongside.
  void take(const std::vector<Output>& outs) {
    for (const Output& o : outs) {
      log_.push_back(o);
      if (o.utterance.text.empty()) continue;
      const auto words = static_cast<double>(split_count(o.utterance.text));
      const Duration length = from_seconds(0.35 * words + 0.3);
      if (o.bml.priority == BmlPriority::Interrupt) queue_.clear();
      if (o.bml.priority == BmlPriority::Merge) {
        alongside_.push_back({o.utterance.bml_id, h_.now() + length});
        continue;
      }
      const TimePoint start = queue_.empty() ? h_.now() : queue_.back().end;
      queue_.push_back({o.utterance.bml_id, start + length});
    }
  }

  void send(EventKind kind, const std::string& area = "", const std::string& text = "", const std::string& value = "") {
    take(h_.send(kind, area, text, value));
  }

  // Runs the clock on to `seconds`, ending lines (the realizer's blockEnd) and firing timers.
  void run_to(double seconds) {
    const TimePoint until = TimePoint{} + from_seconds(seconds);
    while (h_.now() < until) {
      take(h_.wait(kStep));
      finish_due(queue_);
      finish_due(alongside_);
    }
  }

  bool silent() const { return queue_.empty() && alongside_.empty(); }
  TimePoint now() const { return h_.now(); }
  Engine& engine() { return h_.engine(); }
  const std::vector<Output>& log() const { return log_; }

 private:
  struct Line {
    std::string id;
    TimePoint end;
  };

  static EngineOptions kiosk_options() {
    EngineOptions o;
    o.timers_after_speech = true;
    return o;
  }
  static std::size_t split_count(const std::string& text) {
    std::size_t n = 0;
    bool in_word = false;
    for (char c : text) {
      const bool space = c == ' ';
      if (!space && !in_word) ++n;
      in_word = !space;
    }
    return n;
  }
  void finish_due(std::deque<Line>& lines) {
    while (!lines.empty() && lines.front().end <= h_.now()) {
      const std::string id = lines.front().id;
      lines.pop_front();
      send(EventKind::Finished, "", "", id);
    }
  }

  Harness h_;
  std::deque<Line> queue_;
  std::deque<Line> alongside_;
  std::vector<Output> log_;
};

// The visit: two minutes of whatever visitors do, then the ones there stand and face her.
void random_visit(Kiosk& k, std::uint32_t seed, bool& left, bool& right) {
  std::mt19937 rng(seed);
  const std::vector<std::string> said = {"yes", "no", "yes it is", "no I have been here before", "how high are the walls",
                                         "where is the cathedral", "tell me about the history", "how much is a ticket for the walls",
                                         "what time is it", "excuse me", "pardon", "thank you goodbye", "bla the of bla",
                                         "is there a toilet here"};
  auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<unsigned>(n)); };
  double t = 1;
  while (t < 120) {
    k.run_to(t);
    const std::string area = pick(2) == 0 ? "left" : "right";
    bool& here = area == "left" ? left : right;
    switch (pick(10)) {
      case 0:
      case 1:
        if (!here) k.send(EventKind::Arrive, area), here = true;
        break;
      case 2:
        if (here && pick(3) == 0) k.send(EventKind::Leave, area), here = false;
        break;
      case 3:
      case 4:
      case 5:
        if (here) k.send(EventKind::Speech, area, said[static_cast<std::size_t>(pick(static_cast<int>(said.size())))]);
        break;
      case 6:
        if (here) k.send(EventKind::Unrecognized, area);
        break;
      case 7:
        if (left && right) k.send(EventKind::Collision);
        break;
      default:
        if (here) k.send(EventKind::Attention, area, "", pick(2) == 0 ? "away" : "toward");
    }
    t += 0.5 + pick(120) / 10.0;
  }
  k.run_to(t);
  if (!left && !right) k.send(EventKind::Arrive, "left"), left = true;
  if (left) k.send(EventKind::Attention, "left", "", "toward");
  if (right) k.send(EventKind::Attention, "right", "", "toward");
}

std::string recent(const Kiosk& k) {
  std::string out;
  const auto& log = k.log();
  for (std::size_t i = log.size() > 12 ? log.size() - 12 : 0; i < log.size(); ++i)
    out += format_output(log[i], TimePoint{}).substr(0, 110) + "\n";
  return out;
}

// DUBRAVKA_LIVENESS_SEED=N explores 30 other visits from N (the suite runs 1-30; 1-3 under ASan).
std::uint32_t first_seed() {
  const char* from = std::getenv("DUBRAVKA_LIVENESS_SEED");
  return from ? static_cast<std::uint32_t>(std::strtoul(from, nullptr, 10)) : 1u;
}

TEST(Liveness, WhileSomeoneIsThereTheTourNeverStalls) {
  for (std::uint32_t seed = first_seed(); seed < first_seed() + kVisits; ++seed) {
    Kiosk k;
    bool left = false, right = false;
    random_visit(k, seed, left, right);
    // Quiet visitors: she must go on until the tour is over or they said goodbye.
    TimePoint last_sound = k.now();
    const double quiet_from = std::chrono::duration<double>(k.now() - TimePoint{}).count();
    bool over = false;
    for (double t = quiet_from; t < quiet_from + 400 && !over; t += 1) {
      k.run_to(t);
      if (!k.silent()) last_sound = k.now();
      const auto step = k.engine().variable("TourStep").value_or("0");
      const auto& state = k.engine().state();
      over = (state == "Tour" && step == "11") || state == "Farewell";
      ASSERT_LT(std::chrono::duration<double>(k.now() - last_sound).count(), kLongestSilence)
          << "seed " << seed << ": silent since " << std::chrono::duration<double>(last_sound - TimePoint{}).count()
          << " s in state " << state << ", TourStep " << step << "\n" << recent(k);
    }
    EXPECT_TRUE(over) << "seed " << seed << ": the tour did not end in 400 quiet seconds\n" << recent(k);
  }
}

}  // namespace
}  // namespace dubravka::dialogue::testing
