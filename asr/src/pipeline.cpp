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
namespace {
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

bool same_utterance(const Speculation& s, const Utterance& u, int generation) {
  return s.generation == generation && s.start == u.start && s.samples == u.samples.size() && s.collided == u.collided;
}
}  // namespace

struct AsrPipeline::Impl {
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

  std::unique_ptr<Recognizer> load_recognizer(const Worker& w) {
    try {
      return std::make_unique<Recognizer>(options.recognizer);
    } catch (const std::exception& e) {
      spdlog::error("asr: mic.{}: cannot load the recognizer: {}", w.microphone, e.what());
      return nullptr;
    }
  }

  void run_worker(Worker& w) {
    std::unique_ptr<Recognizer> rec = load_recognizer(w);
    int applied = 0;
    while (true) {
      Job job;
      {
        std::unique_lock lock(w.mutex);
        // A new grammar is taken as soon as it comes (the visitor is still listening to the agent's
        // question), not when the answer has been spoken: the first Tour grammar takes 0.3-0.7 s.
        w.wake.wait(lock, [&] { return w.stop || !w.jobs.empty() || grammar_generation.load() != applied; });
        if (w.jobs.empty() && !w.stop) {
          w.busy = true;
          lock.unlock();
          apply_grammar(w, rec.get(), applied);
          lock.lock();
          w.busy = false;
          w.idle.notify_all();
          continue;
        }
        if (w.jobs.empty()) return;  // stop requested and nothing left
        job = std::move(w.jobs.front());
        w.jobs.pop_front();
        // A tentative decode is wasted when the same utterance already follows (longer, or ended).
        if (job.tentative) {
          bool superseded = false;
          for (auto& later : w.jobs) superseded = superseded || later.utterance.start == job.utterance.start;
          if (superseded) continue;
        }
        w.busy = true;
      }
      decode(w, rec.get(), applied, std::move(job));
      {
        std::lock_guard lock(w.mutex);
        w.busy = false;
      }
      w.idle.notify_all();
    }
  }

  void apply_grammar(Worker& w, Recognizer* rec, int& applied) {
    RecognitionGrammar g;
    int gen = 0;
    {
      std::lock_guard lock(grammar_mutex);
      gen = grammar_generation;
      if (gen != applied) g = grammar;
    }
    if (rec && gen != applied) {
      try {
        rec->set_grammar(g);
        std::lock_guard lock(stats_mutex);
        ++stats.grammars_taken;
      } catch (const InputError& e) {
        std::string why;
        for (auto& d : e.diagnostics()) why += (why.empty() ? "" : "; ") + d.to_string();
        spdlog::warn("asr: mic.{}: grammar '{}' refused, keeping the previous one: {}", w.microphone, g.name, why);
        std::lock_guard lock(stats_mutex);
        ++stats.grammar_errors;
      }
    }
    applied = gen;
  }

  void decode(Worker& w, Recognizer* rec, int& applied, Job job) {
    const Utterance& u = job.utterance;
    const double duration = to_seconds(u.end - u.start);
    apply_grammar(w, rec, applied);
    Decoded d;
    const bool reuse = !job.tentative && w.speculation && same_utterance(*w.speculation, u, applied);
    if (reuse) {
      d = std::move(w.speculation->decoded);
    } else if (rec && rec->has_grammar()) {
      try {
        d = rec->decode(u.samples);
      } catch (const std::exception& e) {
        spdlog::error("asr: mic.{}: decoding failed: {}", w.microphone, e.what());
        d = Decoded{};
        d.grammar = rec->grammar_name();
      }
    }
    if (job.tentative) {
      w.speculation = Speculation{u.start, u.samples.size(), u.collided, applied, std::move(d)};
      return;
    }
    const bool had_speculation = w.speculation.has_value();
    w.speculation.reset();
    if (d.recognized) {
      SpeechRecognized r;
      r.area = u.area;
      r.text = d.text;
      for (auto wd : d.words) {
        wd.start = std::max(0.0, wd.start - u.lead_in);
        wd.end = std::max(wd.start, wd.end - u.lead_in);
        r.words.push_back(wd);
      }
      r.duration = duration;
      r.confidence = d.confidence;
      r.grammar = d.grammar;
      r.alternatives = d.alternatives;
      publish(std::move(r), u.start);
    } else if (d.non_speech) {
      // A cough, a door, a tone: nobody said anything, so the dialogue hears nothing (no "sorry?"),
      // only that no answer is coming.
      spdlog::debug("asr: mic.{}: {:.2f} s of non-speech ignored", w.microphone, duration);
      ignored(u.area, duration, "non-speech", u.start);
    } else {
      SpeechUnrecognized r;
      r.area = u.area;
      r.duration = duration;
      r.hypothesis = d.hypothesis;
      r.grammar = d.grammar;
      publish(std::move(r), u.start);
    }
    const double latency = std::chrono::duration<double>(Steady::now() - job.endpoint_time).count();
    spdlog::debug("asr: mic.{}: {:.2f} s decoded ({}), result {:.0f} ms after the endpoint, {:.0f} ms of CPU", w.microphone, duration,
                  reuse ? "ahead" : had_speculation ? "again: the one ahead did not fit" : "at the endpoint", latency * 1000, d.cpu_seconds * 1000);
    std::lock_guard lock(stats_mutex);
    if (reuse) ++stats.decoded_ahead;
    else if (had_speculation) ++stats.decoded_ahead_wasted;
    ++stats.utterances;
    ++(d.recognized ? stats.recognized : stats.unrecognized);
    stats.audio_seconds += d.audio_seconds;
    stats.cpu_seconds += d.cpu_seconds;
    stats.latencies.push_back(latency);
  }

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

AsrPipeline::AsrPipeline(Bus& bus, Clock& clock, AsrOptions options) : impl_(std::make_unique<Impl>(bus, clock, std::move(options))) {
  auto& d = *impl_;
  SubscribeOptions inline_options;
  inline_options.delivery = Delivery::Inline;
  inline_options.name = "asr audio";
  d.subscriptions.push_back(bus.subscribe(
      std::string(AudioBlock::kType),
      [&d](const Message& m) {
        const auto* b = m.get<AudioBlock>();
        if (!b || b->samples.empty()) return;
        std::lock_guard lock(d.ep_mutex);
        if (b->sample_rate != kSampleRate) {
          spdlog::warn("asr: mic.{} delivers {} Hz audio; 16000 expected, block ignored", b->microphone, b->sample_rate);
          return;
        }
        const int c = d.channel_for(b->microphone, b->area);
        d.handle(d.endpointer.push(c, m.origin, b->samples));
      },
      inline_options));
  inline_options.name = "asr agent audio";
  d.subscriptions.push_back(bus.subscribe(
      std::string(AgentAudio::kType),
      [&d](const Message& m) {
        const auto* a = m.get<AgentAudio>();
        if (!a) return;
        std::lock_guard lock(d.ep_mutex);
        d.endpointer.push_reference(m.origin, a->sample_rate, a->samples);
      },
      inline_options));
  inline_options.name = "asr grammar";
  d.subscriptions.push_back(bus.subscribe(
      std::string(RecognitionGrammar::kType),
      [this](const Message& m) {
        RecognitionGrammar g;
        if (const auto* typed = m.get<RecognitionGrammar>()) {
          g = *typed;
        } else {
          try {
            g = m.payload_json().get<RecognitionGrammar>();
          } catch (const std::exception& e) {
            spdlog::warn("asr: unreadable dialogue.grammar message: {}", e.what());
            return;
          }
        }
        try {
          set_grammar(g);
        } catch (const InputError& e) {
          std::string why;
          for (auto& diag : e.diagnostics()) why += (why.empty() ? "" : "; ") + diag.to_string();
          spdlog::warn("asr: grammar '{}' refused, keeping the previous one: {}", g.name, why);
          std::lock_guard lock(impl_->stats_mutex);
          ++impl_->stats.grammar_errors;
        }
      },
      inline_options));
  inline_options.name = "asr source status";
  d.subscriptions.push_back(bus.subscribe(
      std::string(SourceStatus::kType),
      [&d](const Message& m) {
        const auto* s = m.get<SourceStatus>();
        if (!s || s->device.rfind("mic.", 0) != 0) return;
        if (s->state != SourceStatus::State::Failed && s->state != SourceStatus::State::Ended) return;
        std::lock_guard lock(d.ep_mutex);
        const int c = d.endpointer.channel_of(s->device.substr(4));
        if (c >= 0) d.handle(d.endpointer.close_channel(c));
      },
      inline_options));
}

AsrPipeline::~AsrPipeline() = default;

void AsrPipeline::set_grammar(const RecognitionGrammar& grammar) {
  const std::filesystem::path source = grammar.name.empty() ? "grammar" : grammar.name;
  if (grammar.jsgf.empty() && grammar.keywords.empty()) throw InputError(Diagnostic{source, 0, 0, "neither a JSGF grammar nor keywords"});
  if (!grammar.jsgf.empty()) parse_jsgf(grammar.jsgf, source);  // throws with every problem
  for (auto& k : grammar.keywords) parse_keywords(k, source);
  {
    std::lock_guard lock(impl_->grammar_mutex);
    impl_->grammar = grammar;
    ++impl_->grammar_generation;
  }
  std::lock_guard lock(impl_->workers_mutex);
  for (auto& w : impl_->workers) {
    { std::lock_guard wl(w->mutex); }  // a worker between its check and its wait sees the new generation
    w->wake.notify_all();
  }
}

void AsrPipeline::add_microphone(const std::string& microphone, const std::string& area) {
  std::lock_guard lock(impl_->ep_mutex);
  impl_->channel_for(microphone, area);
}

void AsrPipeline::finish() {
  {
    std::lock_guard lock(impl_->ep_mutex);
    impl_->handle(impl_->endpointer.flush());
  }
  impl_->wait_idle();
}

AsrStats AsrPipeline::stats() const {
  std::lock_guard lock(impl_->stats_mutex);
  return impl_->stats;
}

}  // namespace dubravka::asr
