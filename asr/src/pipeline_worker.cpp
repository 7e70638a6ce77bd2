// The ASR pipeline's workers: a recognizer per microphone on its own thread, taking each new grammar
// as it comes and decoding utterances (ahead of the endpoint when the tail is in), publishing the results.
#include "pipeline_impl.hpp"

namespace dubravka::asr {

std::unique_ptr<Recognizer> AsrPipeline::Impl::load_recognizer(const Worker& w) {
  try {
    return std::make_unique<Recognizer>(options.recognizer);
  } catch (const std::exception& e) {
    spdlog::error("asr: mic.{}: cannot load the recognizer: {}", w.microphone, e.what());
    return nullptr;
  }
}

void AsrPipeline::Impl::run_worker(Worker& w) {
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

void AsrPipeline::Impl::apply_grammar(Worker& w, Recognizer* rec, int& applied) {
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

void AsrPipeline::Impl::decode(Worker& w, Recognizer* rec, int& applied, Job job) {
  const Utterance& u = job.utterance;
  const double duration = to_seconds(u.end - u.start);
  apply_grammar(w, rec, applied);
  Decoded d;
  const bool reuse = !job.tentative && w.speculation && pipeline_detail::same_utterance(*w.speculation, u, applied);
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

}  // namespace dubravka::asr
