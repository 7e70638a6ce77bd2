#pragma once
// The in-process bus: thread-safe, one delivery thread per queued subscription.
#include <memory>

#include "dubravka/core/bus.hpp"

namespace dubravka {

class LocalBus final : public Bus {
 public:
  LocalBus();
  ~LocalBus() override;
  LocalBus(const LocalBus&) = delete;
  LocalBus& operator=(const LocalBus&) = delete;

  bool publish(Message message) override;
  Subscription subscribe(const std::string& pattern, Handler handler, SubscribeOptions options = {}) override;
  void end_of_stream(const std::string& source) override;
  void shutdown() override;
  BusStats stats() const override;

  struct State;

 private:
  std::shared_ptr<State> state_;
};

}  // namespace dubravka
