// The MQTT bus against a real Mosquitto: every message type crosses it intact, kiosks keep apart,
// foreign and malformed messages are refused, retained state reaches later clients.
#include <gtest/gtest.h>

#include <cstdlib>

#include "broker.hpp"
#include "dubravka/core/behaviour_messages.hpp"
#include "dubravka/core/health_messages.hpp"
#include "dubravka/core/media.hpp"
#include "dubravka/core/perception_messages.hpp"
#include "dubravka/core/pose.hpp"
#include "dubravka/core/speech_messages.hpp"
#include "dubravka/core/time.hpp"

namespace dubravka {
namespace {

using mqtt::MqttBus;
using testing::Broker;
using testing::Collector;

template <class T>
Message sample(T value, int i) {
  Message m;
  m.type = std::string(T::kType);
  m.source = "test." + std::to_string(i);
  m.origin = from_ns(1'000'000'000LL * i + 17);
  m.created = from_ns(1'000'000'000LL * i + 42);
  m.payload = std::make_shared<TypedPayload<T>>(std::move(value));
  return m;
}

// One message of each type the core registry knows; `typed` tells whether the received payload has
// its C++ type again. Raw media are in the list too (they must stay local).
struct Sample {
  Message message;
  std::function<bool(const Message&)> typed;
};

template <class T>
Sample make_sample(T value, int i) {
  return {sample(std::move(value), i), [](const Message& m) { return m.get<T>() != nullptr; }};
}

std::vector<Sample> every_type() {
  std::vector<Sample> out;
  int i = 0;
  VideoFrame frame;
  frame.camera = "front";
  out.push_back(make_sample(frame, ++i));
  AudioBlock block;
  block.microphone = "left";
  block.samples.assign(320, 7);
  out.push_back(make_sample(block, ++i));
  out.push_back(make_sample(SourceStatus{}, ++i));
  BmlRequest bml;
  bml.xml = "<bml id=\"bml1\"><speech id=\"s1\"><text>Dobar dan</text></speech></bml>";
  out.push_back(make_sample(bml, ++i));
  Utterance u;
  u.text = "Welcome to Dubrovnik";
  u.addressee = "left";
  out.push_back(make_sample(u, ++i));
  RealizerFeedback fb;
  fb.kind = "blockProgress";
  fb.id = "bml1:start";
  out.push_back(make_sample(fb, ++i));
  MotionArea motion;
  motion.area = "right";
  motion.present = true;
  motion.activity = 0.25;
  out.push_back(make_sample(motion, ++i));
  FaceOrientation face;
  face.yaw = -12.5;
  face.attention = "agent";
  out.push_back(make_sample(face, ++i));
  Users users;
  users.count = 1;
  users.users.push_back(UserState{"left", true, "agent", 3});
  users.event = "arrival";
  out.push_back(make_sample(users, ++i));
  SpeechActivity act;
  act.speaking = true;
  out.push_back(make_sample(act, ++i));
  SpeechRecognized rec;
  rec.text = "how long are the walls";
  rec.words.push_back(RecognizedWord{"how", 0.1, 0.3, 0.9});
  out.push_back(make_sample(rec, ++i));
  out.push_back(make_sample(SpeechUnrecognized{}, ++i));
  out.push_back(make_sample(SpeechCollision{}, ++i));
  RecognitionGrammar grammar;
  grammar.name = "welcome";
  grammar.keywords = {"yes", "no"};
  out.push_back(make_sample(grammar, ++i));
  out.push_back(make_sample(AgentAudio{}, ++i));
  out.push_back(make_sample(CharacterPose{}, ++i));
  out.push_back(make_sample(Health{}, ++i));
  out.push_back(make_sample(Fault{}, ++i));
  return out;
}

bool local_only(const std::string& type) { return mqtt::MqttBusOptions{}.local_only.count(type) != 0; }

TEST(Mqtt, EveryRegisteredTypeCrossesTheBrokerIntactAndRawMediaStayLocal) {
  Broker broker;
  MqttBus a(broker.client("k1"));
  MqttBus b(broker.client("k1"));
  Collector at_a, at_b;
  auto sa = at_a.collect(a);
  auto sb = at_b.collect(b);
  const std::vector<Sample> samples = every_type();
  ASSERT_EQ(samples.size(), 18u);  // every type MessageRegistry::with_core_types() knows
  std::size_t crossing = 0;
  for (const auto& s : samples) {
    a.publish(s.message);
    crossing += local_only(s.message.type) ? 0 : 1;
  }
  ASSERT_TRUE(at_b.wait_for(crossing)) << at_b.size() << " of " << crossing << " arrived";
  ASSERT_TRUE(at_a.wait_for(samples.size()));
  a.shutdown();
  b.shutdown();
  EXPECT_EQ(at_a.size(), samples.size()) << "local subscribers get each message once, not again from the broker";
  EXPECT_EQ(at_b.size(), crossing);
  for (const auto& s : samples) {
    const Message& sent = s.message;
    const auto got = at_b.messages();
    auto it = std::find_if(got.begin(), got.end(), [&](const Message& m) { return m.type == sent.type; });
    if (local_only(sent.type)) {
      EXPECT_EQ(it, got.end()) << sent.type << " crossed the broker";
      continue;
    }
    ASSERT_NE(it, got.end()) << sent.type << " did not arrive";
    EXPECT_EQ(it->source, sent.source);
    EXPECT_EQ(it->origin, sent.origin) << sent.type;
    EXPECT_EQ(it->created, sent.created) << sent.type;
    EXPECT_EQ(it->payload_json(), sent.payload_json()) << sent.type;
    EXPECT_TRUE(s.typed(*it)) << sent.type << " arrived without its C++ type";
  }
  EXPECT_EQ(a.mqtt_stats().sent, crossing);
  EXPECT_EQ(b.mqtt_stats().received, crossing);
  EXPECT_EQ(b.mqtt_stats().lost, 0u);
}

TEST(Mqtt, TwoKiosksOnOneBrokerKeepTheirMessagesApart) {
  Broker broker;
  MqttBus k1a(broker.client("k1")), k1b(broker.client("k1"));
  MqttBus k2a(broker.client("k2")), k2b(broker.client("k2"));
  Collector at_k1b, at_k2b;
  auto s1 = k1b.subscribe("dialogue.utterance", at_k1b.handler());
  auto s2 = k2b.subscribe("dialogue.utterance", at_k2b.handler());
  for (int i = 0; i < 20; ++i) {
    Utterance u;
    u.text = "one " + std::to_string(i);
    k1a.publish(sample(u, i));
    u.text = "two " + std::to_string(i);
    k2a.publish(sample(u, i));
  }
  ASSERT_TRUE(at_k1b.wait_for(20));
  ASSERT_TRUE(at_k2b.wait_for(20));
  k1a.shutdown();
  k2a.shutdown();
  k1b.shutdown();
  k2b.shutdown();
  ASSERT_EQ(at_k1b.size(), 20u);
  ASSERT_EQ(at_k2b.size(), 20u);
  const auto one = at_k1b.messages();
  const auto two = at_k2b.messages();
  for (int i = 0; i < 20; ++i) {  // each kiosk its own, in order
    EXPECT_EQ(one[i].get<Utterance>()->text, "one " + std::to_string(i));
    EXPECT_EQ(two[i].get<Utterance>()->text, "two " + std::to_string(i));
  }
}

// QoS 1 messages wait for the broker's in-flight window while QoS 0 ones sent after them go ahead:
// a burst of both arrives whole, and nothing is taken for lost or duplicated.
TEST(Mqtt, ABurstOfMixedQosArrivesWholeWithoutFalseLosses) {
  Broker broker;
  MqttBus a(broker.client("k1"));
  MqttBus b(broker.client("k1"));
  Collector got;
  auto s = got.collect(b);
  constexpr int kCount = 3000;
  for (int i = 0; i < kCount; ++i) {
    if (i % 3 == 0) {
      Utterance u;
      u.text = std::to_string(i);
      a.publish(sample(u, i));
    } else {
      MotionArea m;
      m.activity = i;
      a.publish(sample(m, i));
    }
  }
  ASSERT_TRUE(got.wait_for(kCount, std::chrono::seconds(20))) << got.size();
  a.shutdown();
  b.shutdown();
  const mqtt::MqttStats st = b.mqtt_stats();
  EXPECT_EQ(st.received, static_cast<std::uint64_t>(kCount));
  EXPECT_EQ(st.lost, 0u);
  EXPECT_EQ(st.duplicates, 0u);
  // Each QoS level in its own order.
  int last_utterance = -1;
  for (const Message& m : got.messages())
    if (const auto* u = m.get<Utterance>()) {
      EXPECT_GT(std::stoi(u->text), last_utterance);
      last_utterance = std::stoi(u->text);
    }
}

// A client that stops right after a burst: its QoS 0 messages count as published once written to its
// socket, and the broker may not have read them yet. The client's own messages come back to it
// (it subscribes to its kiosk); closing a socket with those unread resets the connection, and the broker
// would drop what it had not read: the last messages of a replay never reached the far clients.
TEST(Mqtt, AClientThatStopsRightAfterABurstLosesNothingOnTheWay) {
  Broker broker;
  MqttBus a(broker.client("k1"));
  MqttBus b(broker.client("k1"));
  Collector got;
  auto s = got.collect(b);
  constexpr int kCount = 8000;  // under the outgoing queue's capacity
  for (int i = 0; i < kCount; ++i) {
    MotionArea m;
    m.activity = i;
    m.area = std::string(400, 'x');
    a.publish(sample(m, i));
  }
  a.shutdown();
  const mqtt::MqttStats sent = a.mqtt_stats();
  EXPECT_EQ(sent.sent, static_cast<std::uint64_t>(kCount));
  EXPECT_EQ(sent.queue_dropped, 0u);
  EXPECT_TRUE(got.wait_for(kCount, std::chrono::seconds(30))) << got.size();
  b.shutdown();
  EXPECT_EQ(b.mqtt_stats().received, static_cast<std::uint64_t>(kCount));
}

int mosquitto_pub(const Broker& broker, const std::string& topic, const std::string& data) {
  const std::string cmd = "mosquitto_pub -h 127.0.0.1 -p " + std::to_string(broker.port()) + " -q 1 -t '" + topic +
                          "' -m '" + data + "'";
  return std::system(cmd.c_str());
}

TEST(Mqtt, MessagesNotOfTheirTopicOrMalformedAreRefused) {
  Broker broker;
  MqttBus bus(broker.client("k1"));
  Collector got;
  auto s = bus.subscribe("*", got.handler());
  const std::string bml_envelope =
      R"({"type":"output.bml","source":"x","sender":"intruder","seq":1,"origin_ns":0,"created_ns":0,"payload":{"xml":"<bml/>"}})";
  // Output BML smuggled in on the users' topic, not JSON, a payload that does not fit its type.
  ASSERT_EQ(mosquitto_pub(broker, "dubravka/k1/input.users", bml_envelope), 0);
  ASSERT_EQ(mosquitto_pub(broker, "dubravka/k1/output.bml", "not json"), 0);
  ASSERT_EQ(mosquitto_pub(broker, "dubravka/k1/input.users",
                          R"({"type":"input.users","source":"x","sender":"y","seq":1,"origin_ns":0,"created_ns":0,"payload":{"count":"many"}})"),
            0);
  // Then one that is right: it arrives, and it is the only one.
  ASSERT_EQ(mosquitto_pub(broker, "dubravka/k1/output.bml", bml_envelope), 0);
  ASSERT_TRUE(got.wait_for(1));
  bus.shutdown();
  EXPECT_EQ(got.size(), 1u);
  EXPECT_EQ(got.messages()[0].type, "output.bml");
  const mqtt::MqttStats st = bus.mqtt_stats();
  EXPECT_EQ(st.foreign, 1u);
  EXPECT_EQ(st.malformed, 2u);
  EXPECT_EQ(st.received, 1u);
}

TEST(Mqtt, RetainedUsersReachAClientStartedLater) {
  Broker broker;
  Users users;
  users.count = 2;
  users.event = "arrival";
  users.area = "right";
  {
    MqttBus perception(broker.client("k1"));
    perception.publish(sample(users, 5));
    perception.publish(sample(Utterance{}, 6));  // not retained
    perception.shutdown();
  }
  MqttBus restarted(broker.client("k1"));  // e.g. the dialogue, restarted
  Collector later_got;
  auto s2 = restarted.subscribe("*", later_got.handler());
  EXPECT_FALSE(later_got.wait_for(1, std::chrono::milliseconds(200))) << "held until the components are subscribed";
  EXPECT_EQ(restarted.take_retained(), 1u);
  ASSERT_TRUE(later_got.wait_for(1));
  restarted.shutdown();
  EXPECT_EQ(later_got.size(), 1u);
  EXPECT_EQ(later_got.messages()[0].get<Users>()->count, 2);
  EXPECT_EQ(later_got.messages()[0].origin, from_ns(5'000'000'017LL));

  mqtt::MqttBusOptions replay = broker.client("k1");
  replay.resume_retained = false;  // a replay takes nothing left over from earlier runs
  MqttBus replaying(replay);
  Collector replay_got;
  auto s3 = replaying.subscribe("*", replay_got.handler());
  EXPECT_FALSE(replay_got.wait_for(1, std::chrono::milliseconds(500)));
  replaying.shutdown();
  EXPECT_EQ(replaying.mqtt_stats().retained_skipped, 1u);
}

TEST(Mqtt, BusAddresses) {
  const mqtt::MqttBusOptions o = mqtt::parse_bus_url("mqtt://guide@kiosk-box.local:1884/stradun-1");
  EXPECT_EQ(o.host, "kiosk-box.local");
  EXPECT_EQ(o.port, 1884);
  EXPECT_EQ(o.kiosk, "stradun-1");
  EXPECT_EQ(o.username, "guide");
  EXPECT_EQ(mqtt::parse_bus_url("mqtt://127.0.0.1/k").port, 1883);
  for (const char* bad : {"mqtt://host:1883/", "mqtt://host/a/b", "mqtt://host/k+", "tcp://host/k", "mqtt://host:99999/k",
                          "mqtt://host/#"})
    EXPECT_THROW(mqtt::parse_bus_url(bad), mqtt::MqttError) << bad;
  EXPECT_EQ(mqtt::qos_for("input.motion.area"), 0);
  EXPECT_EQ(mqtt::qos_for("realizer.pose"), 0);
  EXPECT_EQ(mqtt::qos_for("output.bml"), 1);
  EXPECT_EQ(mqtt::qos_for("dialogue.utterance"), 1);
  EXPECT_EQ(mqtt::qos_for("realizer.feedback"), 1);
}

}  // namespace
}  // namespace dubravka
