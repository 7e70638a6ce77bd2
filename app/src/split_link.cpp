#include "split_link.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include <spdlog/spdlog.h>

#include "dubravka/core/speech_messages.hpp"
#include "dubravka/core/time.hpp"

namespace dubravka::app {

SplitLink::SplitLink(const std::string& url, std::string role, Clock& clock, bool resume_retained)
    : role_(std::move(role)), clock_(clock), virtual_(dynamic_cast<VirtualClock*>(&clock)) {
  mqtt::MqttBusOptions options = mqtt::parse_bus_url(url);
  options.resume_retained = resume_retained;
  // With the process id: a restarted component is a new sender (its sequence numbers start again).
  options.client_id = "dubravka-" + options.kiosk + "-" + role_ + "-" + std::to_string(::getpid());
  local_only_ = options.local_only;
  // Lockstep keeps the queues short; a long session still sends its poses and voice without a drop.
  options.queue_capacity = 1 << 16;
  options.retained.insert(std::string(mqtt::ClockSkew::kType));
  if (role_ == "dialogue") {  // its saved state: what a restarted dialogue goes on from (split_stages.cpp)
    options.retained.insert(std::string(mqtt::DialogueSnapshot::kType));
    options.resume_always.insert(std::string(mqtt::DialogueSnapshot::kType));
  }
  bus_ = std::make_unique<mqtt::MqttBus>(std::move(options), mqtt::split_registry());
  SubscribeOptions now;
  now.name = "split clock probes";
  now.delivery = Delivery::Inline;
  probes_ = bus_->subscribe(std::string(mqtt::ClockProbe::kType), [this](const Message& m) {
    if (const auto* p = m.get<mqtt::ClockProbe>()) on_probe(*p);
  }, now);
}

SplitLink::~SplitLink() { shutdown(); }

void SplitLink::on_probe(const mqtt::ClockProbe& p) {
  if (p.from == role_) return;
  const std::int64_t at = to_ns(wall_.now());
  if (p.to.empty()) {  // a probe: answered at once, past the tick logic (wall time is not session time)
    mqtt::ClockProbe answer{role_, p.from, p.id, p.sent_ns, at};
    bus_->publish(make_message(std::move(answer), role_, clock_.now(), clock_));
    return;
  }
  if (p.to != role_) return;
  mqtt::ClockSkew::Peer e;
  e.rtt_ms = static_cast<double>(at - p.sent_ns) / 1e6;
  e.offset_ms = (static_cast<double>(p.seen_ns) - (static_cast<double>(p.sent_ns) + static_cast<double>(at)) / 2) / 1e6;
  std::lock_guard lock(skew_mutex_);
  auto& last = samples_[p.from];
  last.push_back(e);
  if (last.size() > 8) last.pop_front();
}

std::map<std::string, mqtt::ClockSkew::Peer> SplitLink::skew() const {
  std::lock_guard lock(skew_mutex_);
  std::map<std::string, mqtt::ClockSkew::Peer> out;
  for (const auto& [peer, last] : samples_) {
    // The shortest round trip of the last few: the least queueing, the tightest bound on the offset.
    auto best = std::min_element(last.begin(), last.end(), [](const auto& a, const auto& b) { return a.rtt_ms < b.rtt_ms; });
    if (best != last.end()) out[peer] = *best;
  }
  return out;
}

void SplitLink::start_probes(std::chrono::milliseconds interval) {
  if (prober_.joinable()) return;
  prober_ = std::thread([this, interval] {
    std::uint64_t id = 0;
    for (TimePoint next = wall_.now(); wall_.sleep_until(next); next += interval) {
      mqtt::ClockProbe p{role_, "", ++id, to_ns(wall_.now()), 0};
      bus_->publish(make_message(std::move(p), role_, clock_.now(), clock_));
      const auto now = skew();
      bool moved = false;
      for (const auto& [peer, e] : now) {
        auto it = reported_.find(peer);
        if (it == reported_.end() || std::abs(it->second.offset_ms - e.offset_ms) > 1.0) {
          // Beyond 50 ms the machines' clocks disagree enough to mislead whoever compares their logs.
          spdlog::log(std::abs(e.offset_ms) > 50 ? spdlog::level::warn : spdlog::level::info,
                      "clock: {} to {}: offset {:+.3f} ms (round trip {:.3f} ms)", role_, peer, e.offset_ms, e.rtt_ms);
          moved = true;
        }
      }
      if (moved || (id % 8 == 0 && !now.empty())) {
        reported_ = now;
        mqtt::ClockSkew c{role_, now};
        bus_->publish(make_message(std::move(c), role_, clock_.now(), clock_));
      }
    }
  });
}

void SplitLink::follow(std::set<std::string> roles) {
  followed_ = std::move(roles);
  SubscribeOptions now;
  now.delivery = Delivery::Inline;
  if (virtual_) {  // live, every clock is the wall's: no ticks
    now.name = "split clock";
    subscriptions_.push_back(bus_->subscribe(std::string(mqtt::ClockTick::kType), [this](const Message& m) {
      const auto* t = m.get<mqtt::ClockTick>();
      if (t && followed_.count(t->from) && m.origin > virtual_->now()) virtual_->set(m.origin);
    }, now));
  }
  now.name = "split end of stream";
  subscriptions_.push_back(bus_->subscribe(std::string(mqtt::SplitControl::kType), [this](const Message& m) {
    const auto* c = m.get<mqtt::SplitControl>();
    if (c && c->what == "end_of_stream" && followed_.count(c->from))
      bus_->end_of_stream(c->detail.value("source", std::string()));
  }, now));
}

bool SplitLink::publish(Message message) {
  std::lock_guard lock(mutex_);
  const bool crosses = !local_only_.count(message.type);
  // The dialogue's saved state is bookkeeping too: it asks the realizer for no round.
  const bool own = message.type.rfind("split.", 0) == 0 || message.type == mqtt::DialogueSnapshot::kType;
  const TimePoint now = clock_.now();
  if (virtual_ && crosses && message.type != mqtt::ClockTick::kType && (!announced_ || now != announced_at_)) {
    announced_ = true;
    announced_at_ = now;
    bus_->publish(make_message(mqtt::ClockTick{role_}, role_, now, clock_));
  }
  if (crosses && !own) ++sent_;
  return bus_->publish(std::move(message));
}

Subscription SplitLink::subscribe(const std::string& pattern, Handler handler, SubscribeOptions options) {
  return bus_->subscribe(pattern, std::move(handler), std::move(options));
}

void SplitLink::end_of_stream(const std::string& source) {
  bus_->end_of_stream(source);
  send_control("end_of_stream", {{"source", source}});
}

void SplitLink::shutdown() {
  wall_.interrupt();
  if (prober_.joinable()) prober_.join();
  for (auto& s : subscriptions_) s.unsubscribe();
  probes_.unsubscribe();
  if (bus_) bus_->shutdown();
}

BusStats SplitLink::stats() const { return bus_->stats(); }

void SplitLink::report(std::ostream& out, const std::string& who) const {
  const mqtt::MqttStats s = bus_->mqtt_stats();
  // One write: the components share the replay's standard error, and a line written piece by piece
  // came out mixed with another component's ("dubravka component inputsdubravka component dialogue: ...").
  out << fmt::format("{}: mqtt: {} sent, {} received, {} lost (gaps), {} unconfirmed, {} dropped, {} connection(s)\n", who,
                     s.sent, s.received, s.lost, s.unconfirmed, s.queue_dropped, s.connects)
      << std::flush;
}

void SplitLink::carry_agent_voice_out() {
  SubscribeOptions now;
  now.delivery = Delivery::Inline;
  now.name = "split agent voice";
  subscriptions_.push_back(bus_->subscribe(std::string(AgentAudio::kType), [this](const Message& m) {
    if (const auto* a = m.get<AgentAudio>()) publish(make_message(mqtt::AgentPcm{a->sample_rate, a->samples}, m.source, m.origin, clock_));
  }, now));
}

void SplitLink::carry_agent_voice_in() {
  SubscribeOptions now;
  now.delivery = Delivery::Inline;
  now.name = "split agent voice in";
  subscriptions_.push_back(bus_->subscribe(std::string(mqtt::AgentPcm::kType), [this](const Message& m) {
    if (const auto* a = m.get<mqtt::AgentPcm>()) publish(make_message(AgentAudio{a->sample_rate, a->samples}, m.source, m.origin, clock_));
  }, now));
}

Subscription SplitLink::on_control(std::function<void(const mqtt::SplitControl&)> handler, std::string name) {
  SubscribeOptions now;
  now.delivery = Delivery::Inline;
  now.name = std::move(name);
  return bus_->subscribe(std::string(mqtt::SplitControl::kType), [handler = std::move(handler)](const Message& m) {
    if (const auto* c = m.get<mqtt::SplitControl>()) handler(*c);
  }, now);
}

void SplitLink::close(std::vector<Subscription>& subs, std::ostream& out, const std::string& who) {
  shutdown();
  for (auto& s : subs) s.unsubscribe();
  report(out, who);
}

std::uint64_t SplitLink::take_sent() {
  std::lock_guard lock(mutex_);
  const std::uint64_t n = sent_;
  sent_ = 0;
  return n;
}

void SplitLink::send_control(const std::string& what, nlohmann::json detail) {
  publish(make_message(mqtt::SplitControl{role_, what, std::move(detail)}, role_, clock_.now(), clock_));
}

void SplitLink::send_step(mqtt::SplitStep step) {
  step.from = role_;
  publish(make_message(std::move(step), role_, clock_.now(), clock_));
}

void ReadyRoll::add(const std::string& who) {
  std::lock_guard lock(mutex);
  ready.insert(who);
  changed.notify_all();
}

bool await_ready(ReadyRoll& roll, SplitLink& link, const std::vector<std::string>& needed,
                 const std::function<nlohmann::json()>& hello, double wait_s, const std::atomic<bool>& stop,
                 const std::string& who) {
  SystemClock wall;  // how long to wait is the operator's time, whatever the session clock
  const TimePoint until = wall.now() + from_seconds(wait_s);
  std::unique_lock lock(roll.mutex);
  auto all = [&] {
    return std::all_of(needed.begin(), needed.end(), [&](const std::string& c) { return roll.ready.count(c) != 0; });
  };
  while (!all()) {
    if (stop) return false;
    if (wall.now() > until) {
      std::cerr << who << ": not ready within " << wait_s << " s:";
      for (const std::string& c : needed)
        if (!roll.ready.count(c)) std::cerr << " " << c;
      std::cerr << "\n";
      return false;
    }
    lock.unlock();
    link.send_control("hello", hello());
    lock.lock();
    roll.changed.wait_for(lock, std::chrono::milliseconds(300));
  }
  return true;
}

std::unique_ptr<SplitLink> connect_or_say(const std::string& url, const std::string& role, Clock& clock, const std::string& who,
                                          bool resume_retained) {
  try {
    return std::make_unique<SplitLink>(url, role, clock, resume_retained);
  } catch (const std::exception& e) {
    std::cerr << who << ": --bus: " << e.what() << "\n";
    return nullptr;
  }
}

}  // namespace dubravka::app
