#include "split_link.hpp"

#include <spdlog/spdlog.h>

namespace dubravka::app {

SplitLink::SplitLink(const std::string& url, std::string role, VirtualClock& clock, bool resume_retained)
    : role_(std::move(role)), clock_(clock) {
  mqtt::MqttBusOptions options = mqtt::parse_bus_url(url);
  options.resume_retained = resume_retained;
  options.client_id = "dubravka-" + options.kiosk + "-" + role_;
  local_only_ = options.local_only;
  // Lockstep keeps the queues short; a long session still sends its poses and voice without a drop.
  options.queue_capacity = 1 << 16;
  bus_ = std::make_unique<mqtt::MqttBus>(std::move(options), mqtt::split_registry());
}

SplitLink::~SplitLink() { shutdown(); }

void SplitLink::follow(std::set<std::string> roles) {
  followed_ = std::move(roles);
  SubscribeOptions now;
  now.name = "split clock";
  now.delivery = Delivery::Inline;
  subscriptions_.push_back(bus_->subscribe(std::string(mqtt::ClockTick::kType), [this](const Message& m) {
    const auto* t = m.get<mqtt::ClockTick>();
    if (t && followed_.count(t->from) && m.origin > clock_.now()) clock_.set(m.origin);
  }, now));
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
  const bool own = message.type.rfind("split.", 0) == 0;
  const TimePoint now = clock_.now();
  if (crosses && message.type != mqtt::ClockTick::kType && (!announced_ || now != announced_at_)) {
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
  for (auto& s : subscriptions_) s.unsubscribe();
  if (bus_) bus_->shutdown();
}

BusStats SplitLink::stats() const { return bus_->stats(); }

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

}  // namespace dubravka::app
