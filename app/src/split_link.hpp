#pragma once
// One component's connection to the others (components as processes, docs/mqtt.md): the MQTT bus with
// the session clock carried across it. What a component publishes goes through link.bus(), which sends
// a split.tick before the first message at each new time of the component's clock; the component's own
// clock follows the ticks of the role it listens to (never the wall clock in a replay).
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <deque>
#include <ostream>
#include <map>
#include <thread>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "dubravka/core/bus.hpp"
#include "dubravka/core/clock.hpp"
#include "dubravka/mqtt/mqtt_bus.hpp"
#include "dubravka/mqtt/split_messages.hpp"

namespace dubravka::app {

class SplitLink final : public Bus {
 public:
  // Connects to the broker at `url` (mqtt://host:port/kiosk) as component `role`; `resume_retained`
  // false in a replay. Throws mqtt::MqttError / std::runtime_error when the broker cannot be used.
  // A live component (cameras and microphones, no recording) passes the system clock: its origins are
  // wall times, nothing follows ticks and none are sent.
  SplitLink(const std::string& url, std::string role, Clock& clock, bool resume_retained);
  ~SplitLink() override;

  // The clock follows the split.tick messages of these roles (and end_of_stream they forward).
  void follow(std::set<std::string> roles);

  bool publish(Message message) override;
  Subscription subscribe(const std::string& pattern, Handler handler, SubscribeOptions options = {}) override;
  // Also sent to the other processes (split.control end_of_stream), so their origin-ordered
  // subscriptions stop waiting for the source too.
  void end_of_stream(const std::string& source) override;
  void shutdown() override;
  BusStats stats() const override;

  // Messages other than split.* sent to the broker since the last take (the lockstep's rounds).
  std::uint64_t take_sent();
  void send_control(const std::string& what, nlohmann::json detail = nlohmann::json::object());
  void send_step(mqtt::SplitStep step);

  // Clock-offset probes every `interval` of wall time (mqtt::ClockProbe): the estimates go out as
  // split.clock (retained) and into the log when they move by more than a millisecond.
  void start_probes(std::chrono::milliseconds interval = std::chrono::seconds(2));
  std::map<std::string, mqtt::ClockSkew::Peer> skew() const;

  // "<who>: mqtt: ... connection(s)": what crossed the broker and what was lost on the way (a broker
  // that went away: messages unconfirmed, other senders' sequence gaps), at the component's end.
  void report(std::ostream& out, const std::string& who) const;

  // Her voice across the broker: the realizer's AgentAudio out as mqtt::AgentPcm (to the inputs' echo
  // suppression and the render's sound track), and at the inputs back in as AgentAudio, where the ASR
  // tells the loudspeaker from a visitor with it. Both end with shutdown().
  void carry_agent_voice_out();
  void carry_agent_voice_in();
  // Each split.control message from the others, delivered inline (in order, on the network thread).
  Subscription on_control(std::function<void(const mqtt::SplitControl&)> handler, std::string name = "split control");
  // A component's last lines: the link shut down, `subs` ended, what crossed the broker reported.
  void close(std::vector<Subscription>& subs, std::ostream& out, const std::string& who);

  const std::string& role() const { return role_; }
  mqtt::MqttBus& mqtt() { return *bus_; }
  bool live() const { return virtual_ == nullptr; }

 private:
  std::unique_ptr<mqtt::MqttBus> bus_;
  std::string role_;
  Clock& clock_;
  VirtualClock* virtual_;  // null: live
  std::set<std::string, std::less<>> local_only_;
  std::recursive_mutex mutex_;  // a publish and its tick go out together, whichever thread publishes
  bool announced_ = false;
  TimePoint announced_at_{};
  std::uint64_t sent_ = 0;
  std::set<std::string> followed_;
  std::vector<Subscription> subscriptions_;
  // Probes (wall time only: measured and reported, never used to decide).
  void on_probe(const mqtt::ClockProbe& p);
  SystemClock wall_;
  std::thread prober_;
  mutable std::mutex skew_mutex_;
  std::map<std::string, std::deque<mqtt::ClockSkew::Peer>> samples_;
  std::map<std::string, mqtt::ClockSkew::Peer> reported_;
  Subscription probes_;
};

// The components that said "ready" (split.control) to a source's hello.
struct ReadyRoll {
  std::mutex mutex;
  std::condition_variable changed;
  std::set<std::string> ready;
  void add(const std::string& who);
};

// Sends `hello()` every 300 ms until each of `needed` is in `roll`: false when `stop` is set or after
// `wait_s`, then printing "<who>: not ready within N s: <those missing>".
bool await_ready(ReadyRoll& roll, SplitLink& link, const std::vector<std::string>& needed,
                 const std::function<nlohmann::json()>& hello, double wait_s, const std::atomic<bool>& stop,
                 const std::string& who);

// A component's link to the broker (no retained messages: a replay's); null after printing
// "<who>: --bus: <reason>" when the broker cannot be used.
std::unique_ptr<SplitLink> connect_or_say(const std::string& url, const std::string& role, Clock& clock, const std::string& who,
                                          bool resume_retained = false);

}  // namespace dubravka::app
