// `dubravka monitor --bus mqtt://host:port/kiosk --frame [CAMERA] --out F.jpg`: what a kiosk's camera
// sees, from anywhere the broker is reachable. Frames never cross the broker; this asks the process
// beside the camera for its newest one, compressed (input.camera.snapshot, docs/mqtt.md).
#include <unistd.h>

#include <condition_variable>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>

#include "dubravka/core/clock.hpp"
#include "dubravka/core/media.hpp"
#include "dubravka/core/time.hpp"
#include "dubravka/mqtt/mqtt_bus.hpp"
#include "monitor_frame.hpp"

namespace dubravka::app {

int request_frame(const FrameRequestArgs& args) {
  const std::string who = "dubravka monitor --frame";
  if (args.out.empty()) {
    std::cerr << who << ": --out FILE.jpg is required\n";
    return 2;
  }
  SystemClock clock;
  std::unique_ptr<mqtt::MqttBus> bus;
  CameraSnapshotRequest request;
  request.camera = args.camera;
  request.quality = args.quality;
  request.max_width = args.max_width;
  request.id = std::to_string(::getpid()) + "-" + std::to_string(to_ns(clock.now()));
  try {
    mqtt::MqttBusOptions options = mqtt::parse_bus_url(args.bus);
    if (options.kiosk.empty()) throw std::runtime_error("name the kiosk: mqtt://host:port/kiosk");
    options.resume_retained = false;
    options.client_id = "dubravka-" + options.kiosk + "-frame-" + request.id;
    bus = std::make_unique<mqtt::MqttBus>(std::move(options), MessageRegistry::with_core_types());
  } catch (const std::exception& e) {
    std::cerr << who << ": --bus: " << e.what() << "\n";
    return 2;
  }
  std::mutex mutex;
  std::condition_variable arrived;
  std::optional<CameraSnapshot> answer;
  std::string waiting;  // the last "not yet" answer
  SubscribeOptions now;
  now.name = "frame answer";
  now.delivery = Delivery::Inline;
  Subscription sub = bus->subscribe(std::string(CameraSnapshot::kType), [&](const Message& m) {
    const auto* s = m.get<CameraSnapshot>();
    if (!s || s->id != request.id) return;  // another client's
    std::lock_guard lock(mutex);
    // No camera has delivered yet (the kiosk is starting): keep asking; else this is the answer.
    if (!s->error.empty() && s->cameras.empty()) {
      waiting = s->error;
      return;
    }
    answer = *s;
    arrived.notify_all();
  }, now);
  // Asked again every second: a request sent while the kiosk was reconnecting is not lost for good.
  const TimePoint until = clock.now() + from_seconds(args.wait_s);
  std::unique_lock lock(mutex);
  while (!answer && clock.now() < until) {
    lock.unlock();
    bus->publish(make_message(request, "monitor", clock.now(), clock));
    lock.lock();
    arrived.wait_for(lock, std::chrono::seconds(1), [&] { return answer.has_value(); });
  }
  const std::optional<CameraSnapshot> got = answer;
  const std::string last_wait = waiting;
  lock.unlock();
  sub.unsubscribe();
  bus->shutdown();
  if (!got && !last_wait.empty()) {
    std::cerr << who << ": " << last_wait << " (waited " << args.wait_s << " s)\n";
    return 1;
  }
  if (!got) {
    std::cerr << who << ": no answer within " << args.wait_s << " s: is a kiosk with cameras running on " << args.bus << "?\n";
    return 1;
  }
  if (!got->error.empty()) {
    std::cerr << who << ": " << got->error << "; its cameras:";
    for (const std::string& c : got->cameras) std::cerr << " " << c;
    std::cerr << "\n";
    return 1;
  }
  std::ofstream out(args.out, std::ios::binary);
  out.write(reinterpret_cast<const char*>(got->jpeg.data()), static_cast<std::streamsize>(got->jpeg.size()));
  out.close();
  if (!out) {
    std::cerr << who << ": cannot write " << args.out << "\n";
    return 1;
  }
  std::cout << "camera " << got->camera << ", frame " << got->index << ": " << got->width << "x" << got->height
            << " JPEG, " << got->jpeg.size() << " bytes -> " << args.out << std::endl;
  return 0;
}

}  // namespace dubravka::app
