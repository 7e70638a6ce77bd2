// The MQTT bus when things go wrong: a refused password, no broker, the broker restarted mid-stream.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "broker.hpp"
#include "dubravka/core/perception_messages.hpp"
#include "dubravka/core/behaviour_messages.hpp"
#include "dubravka/core/time.hpp"

namespace dubravka {
namespace {

using mqtt::MqttBus;
using mqtt::MqttError;
using testing::Broker;
using testing::Collector;

std::string error_of(const mqtt::MqttBusOptions& o) {
  try {
    MqttBus bus(o);
  } catch (const MqttError& e) {
    return e.what();
  }
  return "";
}

TEST(MqttFaults, ARefusedPasswordIsAClearError) {
  Broker::Options options;
  options.password = true;
  Broker broker(options);
  mqtt::MqttBusOptions good = broker.client("k1");
  EXPECT_NO_THROW(MqttBus bus(good));

  mqtt::MqttBusOptions bad = good;
  bad.password = "wrong";
  const std::string e = error_of(bad);
  EXPECT_NE(e.find("refused kiosk 'k1'"), std::string::npos) << e;
  EXPECT_NE(e.find("127.0.0.1:" + std::to_string(broker.port())), std::string::npos) << e;
  EXPECT_NE(e.find("username and password"), std::string::npos) << e;

  mqtt::MqttBusOptions anonymous = good;
  anonymous.username.clear();
  EXPECT_NE(error_of(anonymous).find("refused"), std::string::npos);
}

TEST(MqttFaults, NoBrokerIsAClearError) {
  int port = 0;
  {
    Broker broker;  // a port that was free a moment ago, now with nobody listening
    port = broker.port();
  }
  mqtt::MqttBusOptions o;
  o.port = port;
  o.kiosk = "k1";
  const std::string e = error_of(o);
  EXPECT_NE(e.find("cannot reach the MQTT broker at 127.0.0.1:" + std::to_string(port)), std::string::npos) << e;
  EXPECT_NE(e.find("refused"), std::string::npos) << e;  // "Connection refused"
}

TEST(MqttFaults, TlsWithTheBrokersCaAndARefusalWithAnother) {
  Broker::Options options;
  options.tls_script = std::string(DUBRAVKA_TEST_DATA) + "/mqtt/make_test_certs.sh";
  options.password = true;
  Broker broker(options);
  {
    MqttBus a(broker.client("k1"));
    MqttBus b(broker.client("k1"));
    Collector got;
    auto s = b.subscribe("*", got.handler());
    Utterance u;
    u.text = "over TLS";
    Message m;
    m.type = std::string(Utterance::kType);
    m.payload = std::make_shared<TypedPayload<Utterance>>(u);
    a.publish(m);
    ASSERT_TRUE(got.wait_for(1));
    EXPECT_EQ(got.messages()[0].get<Utterance>()->text, "over TLS");
  }
  mqtt::MqttBusOptions wrong_ca = broker.client("k1");
  wrong_ca.ca_file = (broker.certs() / "other-ca.crt").string();
  wrong_ca.connect_timeout = std::chrono::milliseconds(1500);
  const std::string e = error_of(wrong_ca);
  EXPECT_NE(e.find("TLS with the MQTT broker at 127.0.0.1:" + std::to_string(broker.port()) + " failed"), std::string::npos) << e;
  mqtt::MqttBusOptions plain = broker.client("k1");
  plain.ca_file.clear();  // no TLS to a TLS listener
  plain.connect_timeout = std::chrono::milliseconds(1500);
  const std::string p = error_of(plain);
  EXPECT_NE(p.find("the MQTT broker at 127.0.0.1:" + std::to_string(broker.port()) + " closed the connection before answering"),
            std::string::npos) << p;
  EXPECT_NE(p.find("mqtts://"), std::string::npos) << p;

}

// The broker goes away for a second under a steady stream and comes back: both clients reconnect, and
// every message the sender published is accounted for: received, or counted as lost or dropped.
TEST(MqttFaults, BrokerRestartedMidStreamEverythingIsAccountedFor) {
  Broker broker;
  mqtt::MqttBusOptions sender_options = broker.client("k1");
  sender_options.queue_capacity = 100;  // small, so that the outage overflows it
  MqttBus sender(sender_options);
  MqttBus receiver(broker.client("k1"));
  Collector got;
  auto s = got.collect(receiver);

  std::atomic<bool> stop{false};
  std::atomic<int> published{0};
  std::thread stream([&] {
    for (int i = 0; !stop; ++i) {
      Message m;
      MotionArea motion;  // QoS 0
      motion.activity = i;
      Utterance u;        // QoS 1
      u.text = std::to_string(i);
      m.source = "stream";
      m.origin = m.created = from_ns(i);
      if (i % 4 == 0) {
        m.type = std::string(Utterance::kType);
        m.payload = std::make_shared<TypedPayload<Utterance>>(u);
      } else {
        m.type = std::string(MotionArea::kType);
        m.payload = std::make_shared<TypedPayload<MotionArea>>(motion);
      }
      sender.publish(std::move(m));
      ++published;
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
  });
  ASSERT_TRUE(got.wait_for(200));
  broker.stop();
  std::this_thread::sleep_for(std::chrono::milliseconds(1200));
  broker.start();
  const std::size_t before = got.size();
  // Both reconnect (backoff 1 s) and the stream flows again.
  bool flowing = false;
  for (int i = 0; i < 100 && !flowing; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    flowing = receiver.mqtt_stats().connects >= 2 && sender.mqtt_stats().connects >= 2 && got.size() > before + 200;
  }
  stop = true;
  stream.join();
  EXPECT_TRUE(flowing) << "after the restart: " << got.size() - before << " received; broker log:\n" << broker.log();
  sender.shutdown();  // sends what is queued
  const mqtt::MqttStats out = sender.mqtt_stats();
  // Everything sent arrives or leaves a gap; wait for the tail.
  for (int i = 0; i < 50; ++i) {
    const mqtt::MqttStats in = receiver.mqtt_stats();
    if (in.received + in.lost >= out.sent) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  receiver.shutdown();
  const mqtt::MqttStats in = receiver.mqtt_stats();
  EXPECT_GE(out.disconnects, 1u);
  EXPECT_GE(in.disconnects, 1u);
  EXPECT_GT(out.queue_dropped + in.lost, 0u) << "an outage of a second under this stream loses something";
  EXPECT_EQ(static_cast<std::uint64_t>(published.load()), out.sent + out.queue_dropped);
  EXPECT_EQ(in.received + in.lost, out.sent) << "received " << in.received << ", lost " << in.lost;
  EXPECT_EQ(got.size(), in.received);
  // The bus statistics carry the losses, so a replay on this bus reports them.
  EXPECT_EQ(receiver.stats().total_dropped(), in.lost);
}

}  // namespace
}  // namespace dubravka
