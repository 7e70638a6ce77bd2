#pragma once
// The ASR pipeline's inside (AsrPipeline::Impl), shared by pipeline.cpp (endpointing, the public
// side) and pipeline_worker.cpp (the recognizers' threads).
#include "dubravka/asr/pipeline.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>

#include <spdlog/spdlog.h>

#include "dubravka/asr/audio.hpp"
#include "dubravka/asr/jsgf.hpp"
#include "dubravka/core/diagnostic.hpp"
#include "dubravka/core/media.hpp"
#include "dubravka/core/message.hpp"
#include "dubravka/core/speech_messages.hpp"

namespace dubravka::asr {

namespace pipeline_detail {
using Steady = std::chrono::steady_clock;

struct Job {
  Utterance utterance;
  Steady::time_point endpoint_time;
  bool tentative = false;  // decoded ahead of the endpoint, kept in case the utterance ends as it is
};

// A decode done ahead of the endpoint and what it was done on.
struct Speculation {
  TimePoint start;
  std::size_t samples = 0;
  bool collided = false;
  int generation = -1;
  Decoded decoded;
};

inline bool same_utterance(const Speculation& s, const Utterance& u, int generation) {
  return s.generation == generation && s.start == u.start && s.samples == u.samples.size() && s.collided == u.collided;
}
}  // namespace pipeline_detail

struct AsrPipeline::Impl {
  using Steady = pipeline_detail::Steady;
  using Job = pipeline_detail::Job;
  using Speculation = pipeline_detail::Speculation;
  Bus& bus;
  Clock& clock;
  AsrOptions options;
  std::mutex ep_mutex;
  Endpointer endpointer;
  std::vector<Subscription> subscriptions;

  std::mutex grammar_mutex;
  RecognitionGrammar grammar;
  std::atomic<int> grammar_generation{0};  // written under grammar_mutex; read by workers to wake

  mutable std::mutex stats_mutex;
  AsrStats stats;

  struct Worker {
    std::thread thread;
    std::mutex mutex;
    std::condition_variable wake, idle;
    std::deque<Job> jobs;
    bool busy = false;
    bool stop = false;
    std::string microphone, area;
    // decode_inline: the recognizer lives here and is used on the delivering thread.
    std::unique_ptr<Recognizer> inline_recognizer;
    bool inline_loaded = false;
    int inline_applied = 0;
    std::optional<Speculation> speculation;  // worker thread only
  };
  std::mutex workers_mutex;
  std::vector<std::unique_ptr<Worker>> workers;

  Impl(Bus& b, Clock& c, AsrOptions o) : bus(b), clock(c), options(std::move(o)), endpointer(endpoint_options(options)) {}

  // A worker starts decoding once the utterance's tail is in (its samples are then final), so the
  // result is ready soon after the end silence instead of a whole decode after it.
  static EndpointerOptions endpoint_options(const AsrOptions& o) {
    EndpointerOptions e = o.endpoint;
    if (o.decode_ahead && !o.decode_inline && e.speculate_after <= 0) e.speculate_after = e.tail;
    return e;
  }

  ~Impl() {
    for (auto& s : subscriptions) s.unsubscribe();
    std::lock_guard lock(workers_mutex);
    for (auto& w : workers) {
      {
        std::lock_guard wl(w->mutex);
        w->stop = true;
      }
      w->wake.notify_all();
    }
    for (auto& w : workers)
      if (w->thread.joinable()) w->thread.join();
  }

  template <class T>
  void publish(T value, TimePoint origin) {
    bus.publish(make_message(std::move(value), options.source, origin, clock));
  }

  // Called with ep_mutex held.
  int channel_for(const std::string& microphone, const std::string& area) {
    int c = endpointer.channel_of(microphone);
    if (c >= 0) return c;
    c = endpointer.add_channel(microphone, area);
    std::lock_guard lock(workers_mutex);
    auto w = std::make_unique<Worker>();
    w->microphone = microphone;
    w->area = area;
    Worker* raw = w.get();
    workers.push_back(std::move(w));
    if (!options.decode_inline) raw->thread = std::thread([this, raw] { run_worker(*raw); });
    return c;
  }

  static bool utterance_follows(const std::vector<EndpointEvent>& events, std::size_t end) {
    for (std::size_t k = end + 1; k < events.size(); ++k)
      if (events[k].channel == events[end].channel && events[k].kind == EndpointEvent::Kind::Utterance) return true;
    return false;
  }

  void ignored(const std::string& area, double duration, const char* reason, TimePoint origin) {
    SpeechIgnored x;
    x.area = area;
    x.duration = duration;
    x.reason = reason;
    publish(std::move(x), origin);
  }

  void handle(std::vector<EndpointEvent> events) {
    for (std::size_t i = 0; i < events.size(); ++i) {
      auto& e = events[i];
      const auto& mic = endpointer_channel(e.channel);
      switch (e.kind) {
        case EndpointEvent::Kind::SpeechStart:
        case EndpointEvent::Kind::SpeechEnd: {
          SpeechActivity a;
          a.microphone = mic.first;
          a.area = mic.second;
          a.speaking = e.kind == EndpointEvent::Kind::SpeechStart;
          publish(std::move(a), e.time);
          // The endpointer hands on the utterance with its end, in the same batch; none: too short.
          if (e.kind == EndpointEvent::Kind::SpeechEnd && !utterance_follows(events, i)) ignored(mic.second, 0.0, "too short", e.time);
          break;
        }
        case EndpointEvent::Kind::Collision: {
          SpeechCollision c;
          c.overlap = e.overlap;
          {
            std::lock_guard lock(stats_mutex);
            ++stats.collisions;
          }
          publish(c, e.time);
          break;
        }
        case EndpointEvent::Kind::Utterance: {
          if (e.utterance->collided && !options.decode_collisions) {
            ignored(e.utterance->area, to_seconds(e.utterance->end - e.utterance->start), "collision", e.utterance->start);
            break;
          }
          Worker* w = nullptr;
          {
            std::lock_guard lock(workers_mutex);
            if (e.channel >= 0 && static_cast<std::size_t>(e.channel) < workers.size()) w = workers[static_cast<std::size_t>(e.channel)].get();
          }
          if (!w) {
            ignored(e.utterance->area, 0.0, "no recognizer", e.utterance->start);
            break;
          }
          if (options.decode_inline) {
            if (!w->inline_loaded) {
              w->inline_loaded = true;
              w->inline_recognizer = load_recognizer(*w);
            }
            decode(*w, w->inline_recognizer.get(), w->inline_applied, {std::move(*e.utterance), Steady::now()});
            break;
          }
          {
            std::lock_guard lock(w->mutex);
            w->jobs.push_back({std::move(*e.utterance), Steady::now()});
          }
          w->wake.notify_all();
          break;
        }
        case EndpointEvent::Kind::Tentative: {
          // Only a worker gains from starting early; an inline decode would just be done twice.
          if (options.decode_inline || (e.utterance->collided && !options.decode_collisions)) break;
          Worker* w = nullptr;
          {
            std::lock_guard lock(workers_mutex);
            if (e.channel >= 0 && static_cast<std::size_t>(e.channel) < workers.size()) w = workers[static_cast<std::size_t>(e.channel)].get();
          }
          if (!w) break;
          {
            std::lock_guard lock(w->mutex);
            w->jobs.push_back({std::move(*e.utterance), Steady::now(), true});
          }
          w->wake.notify_all();
          break;
        }
      }
    }
  }

  std::pair<std::string, std::string> endpointer_channel(int c) {
    std::lock_guard lock(workers_mutex);
    if (c < 0 || static_cast<std::size_t>(c) >= workers.size()) return {"", ""};
    return {workers[static_cast<std::size_t>(c)]->microphone, workers[static_cast<std::size_t>(c)]->area};
  }

  // The worker side (pipeline_worker.cpp): each microphone's recognizer on its thread.
  std::unique_ptr<Recognizer> load_recognizer(const Worker& w);
  void run_worker(Worker& w);
  void apply_grammar(Worker& w, Recognizer* rec, int& applied);
  void decode(Worker& w, Recognizer* rec, int& applied, Job job);

  void wait_idle() {
    std::vector<Worker*> ws;
    {
      std::lock_guard lock(workers_mutex);
      for (auto& w : workers) ws.push_back(w.get());
    }
    for (auto* w : ws) {
      std::unique_lock lock(w->mutex);
      w->idle.wait(lock, [&] { return w->jobs.empty() && !w->busy; });
    }
  }
};

}  // namespace dubravka::asr
